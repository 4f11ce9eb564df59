#include "learner/training/rate_limiter.h"

#include <algorithm>
#include <cmath>

namespace mpdqn::learner {

absl::Status RateLimiterConfig::Validate() const {
  if (!(updates_per_transition > 0.0) || !std::isfinite(updates_per_transition)) {
    return absl::InvalidArgumentError("updates_per_transition must be positive");
  }
  if (min_transitions < 1) return absl::InvalidArgumentError("min_transitions must be >= 1");
  if (max_backlog < 0) return absl::InvalidArgumentError("max_update_backlog must be >= 0");
  return absl::OkStatus();
}

int64_t RateLimiter::UpdatesOwed() const {
  if (!started()) return 0;
  if (config_.free_running) return 1;
  const int64_t allowed = static_cast<int64_t>(
      std::floor(static_cast<double>(inserted_ - config_.min_transitions + 1) *
                 config_.updates_per_transition));
  return std::max<int64_t>(0, allowed - updates_);
}

bool RateLimiter::CanInsert() const {
  return config_.free_running || config_.max_backlog == 0 || UpdatesOwed() <= config_.max_backlog;
}

}  // namespace mpdqn::learner
