// LatencyHistogram: a fixed-bucket histogram of durations, lock-free to observe from any thread.
// Buckets: 10 µs · 2^k for k = 0..19 (10 µs to ~5.2 s) and +Inf, cumulative as Prometheus
// reports them. The env server times its steps with one and the learner its submissions; the
// metrics endpoint (common/metrics) exports them.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

namespace mpdqn {

class LatencyHistogram {
 public:
  static constexpr int kBuckets = 20;
  static constexpr double kFirstBound = 1e-5;  // seconds

  void Observe(double seconds) {
    int i = 0;
    double bound = kFirstBound;
    while (i < kBuckets && seconds > bound) {
      bound *= 2;
      ++i;
    }
    counts_[i].fetch_add(1, std::memory_order_relaxed);  // i == kBuckets: +Inf only
    sum_ns_.fetch_add(static_cast<uint64_t>(seconds * 1e9), std::memory_order_relaxed);
  }

  struct Snapshot {
    std::vector<double> bounds;          // upper bounds of the finite buckets
    std::vector<uint64_t> cumulative;    // observations ≤ each bound, then the total (+Inf)
    double sum_seconds = 0.0;
    uint64_t count = 0;
  };
  Snapshot Take() const {
    Snapshot s;
    uint64_t running = 0;
    double bound = kFirstBound;
    for (int i = 0; i <= kBuckets; ++i) {
      running += counts_[i].load(std::memory_order_relaxed);
      if (i < kBuckets) {
        s.bounds.push_back(bound);
        bound *= 2;
      }
      s.cumulative.push_back(running);
    }
    s.count = running;
    s.sum_seconds = static_cast<double>(sum_ns_.load(std::memory_order_relaxed)) * 1e-9;
    return s;
  }

 private:
  std::array<std::atomic<uint64_t>, kBuckets + 1> counts_{};
  std::atomic<uint64_t> sum_ns_{0};
};

}  // namespace mpdqn
