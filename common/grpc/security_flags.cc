#include "common/grpc/security_flags.h"

#include <mutex>

#include "absl/flags/flag.h"
#include "common/status.h"
#include "spdlog/spdlog.h"

ABSL_FLAG(std::string, auth_token, "",
          "Deprecated (the token shows in ps and /proc): use --auth_token_file. Bearer token: "
          "servers require it on every call, clients send it.");
ABSL_FLAG(bool, allow_plaintext_token, false,
          "Send (clients) or accept (servers) the bearer token without TLS on a non-loopback "
          "address, where anyone on the path can read it. Refused without this flag.");
ABSL_FLAG(std::string, auth_token_file, "", "File holding the bearer token (wins over --auth_token).");
ABSL_FLAG(std::string, tls_cert, "",
          "PEM certificate of this process: served with --tls_key; presented to servers as a "
          "client certificate when --tls_ca is set.");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls_cert.");
ABSL_FLAG(std::string, tls_client_ca, "",
          "Servers: require client certificates signed by this PEM CA (mutual TLS).");
ABSL_FLAG(std::string, tls_ca, "",
          "Clients: connect with TLS and trust this PEM CA (the server's name or IP must be in "
          "its certificate).");

ABSL_FLAG(int32_t, max_calls_per_peer, 1024,
          "Servers: calls one peer address may have open at once, over all its connections "
          "(0 = no cap); beyond it new calls are cancelled.");
ABSL_FLAG(int64_t, grpc_memory_quota_mb, 512,
          "Servers: memory gRPC may use for connections and calls (MiB).");
ABSL_FLAG(double, max_connection_idle_s, 300,
          "Servers: close a connection with no open call after this many seconds (0 = never).");
ABSL_FLAG(double, max_connection_age_s, 0,
          "Servers: close a connection this many seconds old, after 30 s more for its open "
          "calls (0 = never; actors hold their streams for the whole run).");

namespace mpdqn {

absl::StatusOr<std::string> TokenFromFlags() {
  if (!absl::GetFlag(FLAGS_auth_token_file).empty()) {
    return ReadTokenFile(absl::GetFlag(FLAGS_auth_token_file));
  }
  if (!absl::GetFlag(FLAGS_auth_token).empty()) {
    static std::once_flag warned;
    std::call_once(warned, [] {
      spdlog::warn("--auth_token is deprecated: the token shows in ps and /proc to every user of "
                   "this machine; put it in a file only you can read and pass --auth_token_file");
    });
  }
  return absl::GetFlag(FLAGS_auth_token);
}

absl::Status ServerSecurityFromFlags(ServerConfig* server) {
  MPDQN_ASSIGN_OR_RETURN(server->auth_token, TokenFromFlags());
  server->tls_cert_file = absl::GetFlag(FLAGS_tls_cert);
  server->tls_key_file = absl::GetFlag(FLAGS_tls_key);
  server->tls_client_ca_file = absl::GetFlag(FLAGS_tls_client_ca);
  server->allow_plaintext_token = absl::GetFlag(FLAGS_allow_plaintext_token);
  server->max_calls_per_peer = absl::GetFlag(FLAGS_max_calls_per_peer);
  server->memory_quota_bytes = absl::GetFlag(FLAGS_grpc_memory_quota_mb) << 20;
  auto seconds_or_never = [](double s) {
    return s > 0 ? absl::Seconds(s) : absl::InfiniteDuration();
  };
  server->max_connection_idle = seconds_or_never(absl::GetFlag(FLAGS_max_connection_idle_s));
  server->max_connection_age = seconds_or_never(absl::GetFlag(FLAGS_max_connection_age_s));
  return server->Validate();
}

absl::StatusOr<ChannelConfig> ChannelFromFlags(const std::string& target) {
  ChannelConfig c;
  c.target = target;
  MPDQN_ASSIGN_OR_RETURN(c.auth_token, TokenFromFlags());
  c.tls_ca_file = absl::GetFlag(FLAGS_tls_ca);
  if (!c.tls_ca_file.empty()) {
    c.tls_cert_file = absl::GetFlag(FLAGS_tls_cert);
    c.tls_key_file = absl::GetFlag(FLAGS_tls_key);
  }
  c.allow_plaintext_token = absl::GetFlag(FLAGS_allow_plaintext_token);
  MPDQN_RETURN_IF_ERROR(c.Validate());
  spdlog::debug("connecting to {} ({})", target, c.SecurityMode());
  return c;
}

}  // namespace mpdqn
