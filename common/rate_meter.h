// RateMeter: events per second over a sliding window of whole seconds, thread-safe. Used for
// the steps/s, updates/s, ... figures that status calls report.
#pragma once

#include <array>
#include <cstdint>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace mpdqn {

class RateMeter {
 public:
  // Rates are averaged over the last `window_s` (1..kMaxWindow) complete seconds plus the
  // current partial one.
  explicit RateMeter(int window_s = 5);

  void Add(uint64_t n, absl::Time now = absl::Now());
  double PerSecond(absl::Time now = absl::Now()) const;
  uint64_t total() const;

  static constexpr int kMaxWindow = 30;

 private:
  void AdvanceLocked(int64_t second) const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const int window_s_;
  const absl::Time start_;
  mutable absl::Mutex mu_;
  mutable std::array<uint64_t, kMaxWindow + 1> buckets_ ABSL_GUARDED_BY(mu_) = {};
  mutable int64_t current_second_ ABSL_GUARDED_BY(mu_) = 0;
  uint64_t total_ ABSL_GUARDED_BY(mu_) = 0;
};

}  // namespace mpdqn
