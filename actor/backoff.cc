#include "actor/backoff.h"

#include <algorithm>

#include "absl/time/clock.h"

namespace mpdqn::actor {

Backoff::Backoff(uint64_t seed, const std::atomic<bool>* stop, BackoffConfig config)
    : config_(config), stop_(stop), rng_(seed) {}

absl::Duration Backoff::Next() {
  const absl::Duration base =
      std::min(config_.max, config_.initial * static_cast<double>(1 << std::min(attempt_, 20)));
  ++attempt_;
  return base * std::uniform_real_distribution<double>(0.5, 1.0)(rng_);
}

void Backoff::Wait() {
  const absl::Time end = absl::Now() + Next();
  while (!(stop_ && stop_->load())) {
    const absl::Duration left = end - absl::Now();
    if (left <= absl::ZeroDuration()) return;
    absl::SleepFor(std::min(left, absl::Milliseconds(50)));
  }
}

}  // namespace mpdqn::actor
