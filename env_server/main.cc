// mpdqn-env-server: hosts domain instances for actors over gRPC (EnvService).

#include "absl/flags/flag.h"
#include "common/metrics/metrics_flags.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "common/grpc/grpc_util.h"
#include "common/grpc/security_flags.h"
#include "common/logging.h"
#include "common/signals.h"
#include "env_server/domains/registry.h"
#include "env_server/env_service.h"
#include "absl/strings/str_join.h"
#include "spdlog/spdlog.h"

ABSL_FLAG(std::string, address, "127.0.0.1", "Address to listen on (loopback by default).");
ABSL_FLAG(int, port, 50051, "Port to listen on; 0 picks a free port (see --port_file).");
ABSL_FLAG(std::string, port_file, "", "If set, write the bound port to this file once serving.");
ABSL_FLAG(int, max_envs_per_session, 1024, "Most environments one session may open.");
ABSL_FLAG(int, max_sessions, 256, "Most concurrent sessions.");
ABSL_FLAG(bool, insecure, false, "Allow a non-loopback address without a token.");
ABSL_FLAG(int, max_message_bytes, 16 << 20, "Largest accepted message.");
ABSL_FLAG(std::string, log_level, "info", "trace, debug, info, warn, error.");

namespace {

int Fail(const absl::Status& s) {
  spdlog::critical("mpdqn-env-server: {}", s.ToString());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  mpdqn::InstallTerminationHandler();
  absl::SetProgramUsageMessage("Serves the registered domains (Platform, Goal, Half Field Offense) over gRPC.\n  mpdqn-env-server --port 50051");
  absl::ParseCommandLine(argc, argv);
  if (auto s = mpdqn::InitLogging(absl::GetFlag(FLAGS_log_level)); !s.ok()) return Fail(s);

  mpdqn::ServerConfig server;
  server.address = absl::GetFlag(FLAGS_address);
  server.port = absl::GetFlag(FLAGS_port);
  server.insecure = absl::GetFlag(FLAGS_insecure);
  server.max_message_bytes = absl::GetFlag(FLAGS_max_message_bytes);
  if (auto s = mpdqn::ServerSecurityFromFlags(&server); !s.ok()) return Fail(s);

  mpdqn::EnvServiceConfig config;
  config.limits.max_envs_per_session = absl::GetFlag(FLAGS_max_envs_per_session);
  config.max_sessions = absl::GetFlag(FLAGS_max_sessions);
  config.auth_token = server.auth_token;
  if (auto s = config.Validate(); !s.ok()) return Fail(s);

  mpdqn::EnvServiceImpl service(config);
  auto started = mpdqn::StartServer(server, {&service});
  if (!started.ok()) return Fail(started.status());
  const std::string where = server.address + ":" + std::to_string(started->port);
  spdlog::info("mpdqn-env-server listening on {} (domains: {}; max {} envs/session{}{})", where,
               absl::StrJoin(mpdqn::domains::DomainRegistry::Global().ids(), ", "),
               config.limits.max_envs_per_session,
               server.auth_token.empty() ? "" : "; token required",
               server.tls_cert_file.empty()          ? ""
               : server.tls_client_ca_file.empty()   ? "; TLS"
                                                     : "; mutual TLS");
  auto metrics = mpdqn::metrics::StartMetricsFromFlags([&](mpdqn::metrics::MetricsWriter& w) {
    mpdqn::v1::EnvStatusResponse s;
    service.stats().Fill(&s);
    mpdqn::WriteEnvMetrics(s, service.stats().step_latency.Take(), w);
  });
  if (!metrics.ok()) return Fail(metrics.status());
  mpdqn::WritePortFile(absl::GetFlag(FLAGS_port_file), started->port);
  const int sig = mpdqn::WaitForTerminationSignal();
  spdlog::info("signal {}: shutting down", sig);
  started->server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  started->server->Wait();
  spdlog::info("stopped after serving {} steps", service.stats().steps_served());
  return 0;
}
