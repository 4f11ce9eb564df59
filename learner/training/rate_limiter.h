// RateLimiter: the ratio of updates to inserted transitions, as Reverb's SampleToInsertRatio
// limiter keeps samples per insert. Updates begin once `min_transitions` were inserted; from
// then on the t-th transition allows floor((t − min_transitions + 1) · updates_per_transition)
// updates in all (the reference updates once per transition from its threshold on). Inserts
// wait while more than `max_backlog` updates are owed (0 = never), which is the actors'
// back-pressure. Free-running: one update is always owed once started, and inserts never wait.
// Not thread-safe (the Learner holds it under its core mutex).
#pragma once

#include <cstdint>

#include "absl/status/status.h"

namespace mpdqn::learner {

struct RateLimiterConfig {
  double updates_per_transition = 1.0;
  int64_t min_transitions = 1;
  bool free_running = false;
  int64_t max_backlog = 0;
  absl::Status Validate() const;
};

class RateLimiter {
 public:
  explicit RateLimiter(const RateLimiterConfig& config) : config_(config) {}

  void Inserted(int64_t transitions) { inserted_ += transitions; }
  void Updated() { ++updates_; }
  bool started() const { return inserted_ >= config_.min_transitions; }
  // Updates allowed now.
  int64_t UpdatesOwed() const;
  // False while more than max_backlog updates are owed.
  bool CanInsert() const;
  // Updates per inserted transition so far (samples per insert = this × batch size).
  double updates_per_insert() const {
    return inserted_ ? static_cast<double>(updates_) / static_cast<double>(inserted_) : 0.0;
  }
  // After a checkpoint load: count updates from zero again (the loaded ones are not owed).
  void RestartUpdates() { updates_ = 0; }
  int64_t inserted() const { return inserted_; }
  int64_t updates() const { return updates_; }
  const RateLimiterConfig& config() const { return config_; }

 private:
  const RateLimiterConfig config_;
  int64_t inserted_ = 0, updates_ = 0;
};

}  // namespace mpdqn::learner
