// MetricsServer: a process's Prometheus pull endpoint (GET /metrics in the text exposition
// format, written by prometheus-cpp's TextSerializer). It is served by a small HTTP responder
// of its own (one thread; 8 KiB requests, 2 s timeouts, Connection: close) rather than
// prometheus-cpp's civetweb Exposer, which cannot create its threads in processes that load
// Debian's LibTorch: Debian's civetweb gives its threads a fixed 100 KiB stack, and glibc puts
// the static TLS of every loaded library (LibTorch's dependencies: about 106 KB) inside each
// thread's stack, so pthread_create fails with EINVAL (docs/cluster.md#metrics-prometheus;
// tools/diagnostics/civetweb_stack.sh reproduces it).
// What it serves is written at each scrape by the role's callback, from the same figures its
// GetStatus reports (so the two agree), plus LatencyHistograms. Loopback by default; the
// endpoint has no authentication, so a non-loopback --metrics_address is the operator's choice
// (logged). The flags (metrics_flags.h): --metrics_port (0 = off, the default; -1 = a free
// port, see --metrics_port_file), --metrics_address, --metrics_port_file.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/statusor.h"
#include "common/latency_histogram.h"

namespace mpdqn::metrics {

using Labels = std::map<std::string, std::string>;

// Collects metric families during one scrape. Names follow Prometheus' conventions (counters
// end in _total, units in the name); one help text per name.
class MetricsWriter {
 public:
  void Gauge(const std::string& name, const std::string& help, double value,
             const Labels& labels = {});
  void Counter(const std::string& name, const std::string& help, double value,
               const Labels& labels = {});
  void Histogram(const std::string& name, const std::string& help,
                 const LatencyHistogram::Snapshot& snapshot, const Labels& labels = {});
  struct Sample {
    Labels labels;
    double value = 0.0;
    LatencyHistogram::Snapshot histogram;
  };
  struct Family {
    std::string help;
    int type = 0;  // 0 gauge, 1 counter, 2 histogram
    std::vector<Sample> samples;
  };
  const std::map<std::string, Family>& families() const { return families_; }

 private:
  Family& Get(const std::string& name, const std::string& help, int type);
  std::map<std::string, Family> families_;
};

struct MetricsConfig {
  std::string address = "127.0.0.1";
  int port = 0;            // 0 = no endpoint; -1 = any free port
  std::string port_file;   // written with the bound port
  absl::Status Validate() const;
};

class MetricsServer {
 public:
  using Collect = std::function<void(MetricsWriter&)>;
  // Null (and OK) when config.port is 0.
  static absl::StatusOr<std::unique_ptr<MetricsServer>> Start(const MetricsConfig& config,
                                                              Collect collect);
  ~MetricsServer();
  int port() const { return port_; }

 private:
  MetricsServer() = default;
  int fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace mpdqn::metrics
