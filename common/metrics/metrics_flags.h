// The metrics endpoint's flags, one definition for every binary: --metrics_port (0 = off;
// -1 = any free port), --metrics_address (127.0.0.1), --metrics_port_file.
#pragma once

#include <memory>

#include "absl/status/statusor.h"
#include "common/metrics/metrics_server.h"

namespace mpdqn::metrics {

// Starts the endpoint the flags ask for (null when --metrics_port is 0).
absl::StatusOr<std::unique_ptr<MetricsServer>> StartMetricsFromFlags(MetricsServer::Collect collect);

}  // namespace mpdqn::metrics
