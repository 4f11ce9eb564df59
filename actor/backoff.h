// Exponential backoff with jitter for reconnects: the n-th wait is drawn uniformly from
// [½, 1] × min(max, initial · 2ⁿ), so actors that lost the same server do not return in step.
// A wait ends early when `stop` becomes true.
#pragma once

#include <atomic>
#include <cstdint>
#include <random>

#include "absl/time/time.h"

namespace mpdqn::actor {

struct BackoffConfig {
  absl::Duration initial = absl::Milliseconds(100);
  absl::Duration max = absl::Seconds(5);
};

class Backoff {
 public:
  Backoff(uint64_t seed, const std::atomic<bool>* stop, BackoffConfig config = {});
  // The next delay (advances the attempt count).
  absl::Duration Next();
  // Sleeps for Next(), in slices of at most 50 ms so a stop is seen promptly.
  void Wait();
  void Reset() { attempt_ = 0; }
  int attempt() const { return attempt_; }

 private:
  const BackoffConfig config_;
  const std::atomic<bool>* stop_;
  int attempt_ = 0;
  std::mt19937_64 rng_;
};

}  // namespace mpdqn::actor
