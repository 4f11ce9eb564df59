#include "common/grpc/grpc_util.h"

#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/strip.h"
#include "common/grpc/server_door.h"
#include "common/status.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/health_check_service_interface.h"
#include "spdlog/spdlog.h"

namespace mpdqn {

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

absl::Status FromGrpcStatus(const grpc::Status& status) {
  if (status.ok()) return absl::OkStatus();
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
}

bool IsLoopbackAddress(const std::string& host) {
  return host == "localhost" || host == "::1" || host == "[::1]" ||
         absl::StartsWith(host, "127.");
}

std::string TargetHost(const std::string& target) {
  absl::string_view t = target;
  if (absl::StartsWith(t, "unix:") || absl::StartsWith(t, "unix-abstract:")) return "localhost";
  for (absl::string_view scheme : {"dns:///", "dns:", "ipv4:", "ipv6:"}) {
    if (absl::ConsumePrefix(&t, scheme)) break;
  }
  t = t.substr(0, t.find(','));  // ipv4:a:p,b:p: the first address
  if (absl::StartsWith(t, "[")) {
    const size_t close = t.find(']');
    return std::string(t.substr(1, close == absl::string_view::npos ? t.size() : close - 1));
  }
  const size_t colon = t.rfind(':');
  if (colon != absl::string_view::npos && t.find(':') == colon) t = t.substr(0, colon);
  return std::string(t);
}

absl::Status ServerConfig::Validate() const {
  if (address.empty()) return absl::InvalidArgumentError("empty listen address");
  if (port < 0 || port > 65535) {
    return absl::InvalidArgumentError(absl::StrCat("port ", port, " is outside [0, 65535]"));
  }
  if (!IsLoopbackAddress(address) && auth_token.empty() && !insecure) {
    return absl::InvalidArgumentError(absl::StrCat(
        "refusing to listen on non-loopback address '", address,
        "' without an auth token (--auth_token or --auth_token_file) or an explicit --insecure"));
  }
  if (tls_cert_file.empty() != tls_key_file.empty()) {
    return absl::InvalidArgumentError("TLS needs both a certificate and a key file");
  }
  if (!auth_token.empty() && tls_cert_file.empty() && !IsLoopbackAddress(address) &&
      !allow_plaintext_token) {
    return absl::InvalidArgumentError(absl::StrCat(
        "refusing to take the auth token in plaintext on non-loopback address '", address,
        "': anyone on the path could read it; serve TLS (--tls_cert, --tls_key) or pass "
        "--allow_plaintext_token"));
  }
  if (max_threads < 8 || max_streams_per_connection < 1) {
    return absl::InvalidArgumentError(absl::StrCat("max_threads ", max_threads,
                                                   " (at least 8) or max_streams_per_connection ",
                                                   max_streams_per_connection, " (at least 1)"));
  }
  if (max_calls_per_peer < 0 || memory_quota_bytes < (int64_t{16} << 20) ||
      max_ping_strikes < 1 || max_connection_idle < absl::Seconds(1) ||
      max_connection_age < absl::Seconds(1) || max_connection_age_grace < absl::ZeroDuration()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "server limits: max_calls_per_peer ", max_calls_per_peer, " (>= 0), memory quota ",
        memory_quota_bytes, " bytes (>= 16 MiB), max_ping_strikes ", max_ping_strikes,
        " (>= 1), connection idle/age limits of at least 1 s"));
  }
  if (!tls_client_ca_file.empty() && tls_cert_file.empty()) {
    return absl::InvalidArgumentError(
        "a client CA (--tls_client_ca) needs TLS (--tls_cert and --tls_key)");
  }
  if (max_message_bytes < 1024) return absl::InvalidArgumentError("max_message_bytes too small");
  return absl::OkStatus();
}

std::string ServerConfig::SecurityMode() const {
  std::string tls = tls_cert_file.empty()          ? "plaintext"
                    : tls_client_ca_file.empty()   ? "TLS, server certificate only (clients not "
                                                     "authenticated by certificate: no "
                                                     "--tls_client_ca)"
                                                   : "mutual TLS";
  return absl::StrCat(tls, auth_token.empty() ? ", no token" : ", token required",
                      IsLoopbackAddress(address) ? ", loopback only" : "");
}

std::string ChannelConfig::SecurityMode() const {
  std::string tls = tls_ca_file.empty()     ? "plaintext"
                    : tls_cert_file.empty() ? "TLS (no client certificate)"
                                            : "mutual TLS";
  return absl::StrCat(tls, auth_token.empty() ? ", no token" : ", token sent");
}

namespace {

absl::StatusOr<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read '", path, "'"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

absl::StatusOr<std::string> ReadTokenFile(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    return absl::NotFoundError(absl::StrCat("cannot read token file '", path, "'"));
  }
  // PostgreSQL's rule for key files: nothing for others; for the group, read only and only
  // when root owns the file (a secret mounted by root for a group, as Kubernetes does).
  const bool group_ok = st.st_uid == 0 ? (st.st_mode & 030) == 0 : (st.st_mode & 070) == 0;
  if ((st.st_mode & 007) != 0 || !group_ok) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "token file '%s' is open to %s (mode %04o): chmod 600 '%s'", path,
        (st.st_mode & 007) != 0 ? "others" : "its group", st.st_mode & 07777, path));
  }
  MPDQN_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
  std::string token(absl::StripAsciiWhitespace(text));
  if (token.empty()) return absl::InvalidArgumentError(absl::StrCat("token file '", path, "' is empty"));
  return token;
}

absl::StatusOr<StartedServer> StartServer(const ServerConfig& config,
                                          const std::vector<grpc::Service*>& services) {
  MPDQN_RETURN_IF_ERROR(config.Validate());
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  std::shared_ptr<grpc::ServerCredentials> creds;
  if (!config.tls_cert_file.empty()) {
    MPDQN_ASSIGN_OR_RETURN(std::string cert, ReadFile(config.tls_cert_file));
    MPDQN_ASSIGN_OR_RETURN(std::string key, ReadFile(config.tls_key_file));
    grpc::SslServerCredentialsOptions opts(
        config.tls_client_ca_file.empty()
            ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
            : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
    if (!config.tls_client_ca_file.empty()) {
      MPDQN_ASSIGN_OR_RETURN(opts.pem_root_certs, ReadFile(config.tls_client_ca_file));
    }
    opts.pem_key_cert_pairs.push_back({key, cert});
    creds = grpc::SslServerCredentials(opts);
  } else {
    creds = grpc::InsecureServerCredentials();
  }
  grpc::ServerBuilder builder;
  std::string host = config.address;
  if (host.find(':') != std::string::npos && host.front() != '[') host = "[" + host + "]";
  StartedServer out;
  builder.AddListeningPort(absl::StrCat(host, ":", config.port), creds, &out.port);
  builder.SetMaxReceiveMessageSize(config.max_message_bytes);
  builder.SetMaxSendMessageSize(config.max_message_bytes);
  grpc::ResourceQuota quota("mpdqn-server");
  quota.SetMaxThreads(config.max_threads);
  quota.Resize(static_cast<size_t>(config.memory_quota_bytes));
  builder.SetResourceQuota(quota);
  auto door = std::make_unique<ServerDoor>(
      DoorConfig{config.auth_token, config.max_calls_per_peer});
  ServerDoor* door_view = door.get();
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> creators;
  creators.push_back(std::move(door));
  builder.experimental().SetInterceptorCreators(std::move(creators));
  auto millis = [](absl::Duration d) {
    return static_cast<int>(std::min<int64_t>(absl::ToInt64Milliseconds(d), INT32_MAX));
  };
  if (config.max_connection_idle != absl::InfiniteDuration()) {
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_IDLE_MS, millis(config.max_connection_idle));
  }
  if (config.max_connection_age != absl::InfiniteDuration()) {
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_MS, millis(config.max_connection_age));
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_GRACE_MS,
                               millis(config.max_connection_age_grace));
  }
  builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS, config.max_streams_per_connection);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS,
                             static_cast<int>(absl::ToInt64Milliseconds(config.keepalive_time)));
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS,
                             static_cast<int>(absl::ToInt64Milliseconds(config.keepalive_timeout)));
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS, 5000);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MAX_PING_STRIKES, config.max_ping_strikes);
  for (grpc::Service* s : services) builder.RegisterService(s);
  out.server = builder.BuildAndStart();
  if (!out.server || out.port == 0) {
    return absl::UnavailableError(
        absl::StrCat("could not listen on ", host, ":", config.port, " (port in use?)"));
  }
  out.door = door_view;
  out.server->GetHealthCheckService()->SetServingStatus(true);
  spdlog::info("serving on {}:{} ({})", host, out.port, config.SecurityMode());
  return out;
}

void WritePortFile(const std::string& path, int port) {
  if (path.empty()) return;
  std::ofstream(path + ".tmp") << port << "\n";
  std::rename((path + ".tmp").c_str(), path.c_str());
}

grpc::Status CheckAuth(const grpc::ServerContextBase& context, const std::string& token) {
  if (token.empty()) return grpc::Status::OK;
  const auto& md = context.client_metadata();
  auto it = md.find("authorization");
  if (it == md.end()) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "missing authorization metadata");
  }
  const std::string want = "Bearer " + token;
  const grpc::string_ref got = it->second;
  // Constant-time comparison over the expected length.
  unsigned diff = got.size() == want.size() ? 0u : 1u;
  for (size_t i = 0; i < want.size(); ++i) {
    diff |= static_cast<unsigned>(want[i] ^ (i < got.size() ? got.data()[i] : 0));
  }
  if (diff != 0) return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "bad auth token");
  return grpc::Status::OK;
}

absl::Status ChannelConfig::Validate() const {
  if (target.empty()) return absl::InvalidArgumentError("empty target address");
  if (tls_cert_file.empty() != tls_key_file.empty()) {
    return absl::InvalidArgumentError("a client certificate needs both --tls_cert and --tls_key");
  }
  if (!tls_cert_file.empty() && tls_ca_file.empty()) {
    return absl::InvalidArgumentError(
        "a client certificate (--tls_cert) needs TLS to the server (--tls_ca)");
  }
  if (!auth_token.empty() && tls_ca_file.empty() && !IsLoopbackAddress(TargetHost(target)) &&
      !allow_plaintext_token) {
    return absl::InvalidArgumentError(absl::StrCat(
        "refusing to send the auth token in plaintext to '", target,
        "' (not loopback): anyone on the path could read it; connect with TLS (--tls_ca) or "
        "pass --allow_plaintext_token"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<grpc::Channel>> MakeChannel(const ChannelConfig& config) {
  MPDQN_RETURN_IF_ERROR(config.Validate());
  std::shared_ptr<grpc::ChannelCredentials> creds;
  if (!config.tls_ca_file.empty()) {
    grpc::SslCredentialsOptions opts;
    MPDQN_ASSIGN_OR_RETURN(opts.pem_root_certs, ReadFile(config.tls_ca_file));
    if (!config.tls_cert_file.empty()) {
      MPDQN_ASSIGN_OR_RETURN(opts.pem_cert_chain, ReadFile(config.tls_cert_file));
      MPDQN_ASSIGN_OR_RETURN(opts.pem_private_key, ReadFile(config.tls_key_file));
    }
    creds = grpc::SslCredentials(opts);
  } else {
    creds = grpc::InsecureChannelCredentials();
  }
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(config.max_message_bytes);
  args.SetMaxSendMessageSize(config.max_message_bytes);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS,
              static_cast<int>(absl::ToInt64Milliseconds(config.keepalive_time)));
  args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS,
              static_cast<int>(absl::ToInt64Milliseconds(config.keepalive_timeout)));
  args.SetInt(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  args.SetInt(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  // A name with several addresses (a Kubernetes headless Service): calls go round-robin over
  // them, so actors' sessions spread over the env servers. One address: as pick_first.
  args.SetLoadBalancingPolicyName("round_robin");
  // Reconnect quickly after a server restart.
  args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 2000);
  return grpc::CreateCustomChannel(config.target, creds, args);
}

void PrepareContext(grpc::ClientContext* context, const ChannelConfig& config,
                    absl::Duration deadline) {
  if (!config.auth_token.empty()) context->AddMetadata("authorization", "Bearer " + config.auth_token);
  if (deadline != absl::InfiniteDuration()) {
    context->set_deadline(absl::ToChronoTime(absl::Now() + deadline));
  }
}

}  // namespace mpdqn
