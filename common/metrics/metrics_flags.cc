#include "common/metrics/metrics_flags.h"

#include "absl/flags/flag.h"

ABSL_FLAG(int, metrics_port, 0,
          "Serve Prometheus metrics on this port (/metrics; 0 = off, -1 = any free port).");
ABSL_FLAG(std::string, metrics_address, "127.0.0.1",
          "Address of the metrics endpoint (loopback by default; it has no authentication).");
ABSL_FLAG(std::string, metrics_port_file, "", "Write the metrics endpoint's port here.");

namespace mpdqn::metrics {

absl::StatusOr<std::unique_ptr<MetricsServer>> StartMetricsFromFlags(MetricsServer::Collect collect) {
  MetricsConfig c;
  c.port = absl::GetFlag(FLAGS_metrics_port);
  c.address = absl::GetFlag(FLAGS_metrics_address);
  c.port_file = absl::GetFlag(FLAGS_metrics_port_file);
  return MetricsServer::Start(c, std::move(collect));
}

}  // namespace mpdqn::metrics
