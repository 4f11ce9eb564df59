#include "learner/training/learner_core.h"

#include <cmath>

#include "common/status.h"

namespace mpdqn::learner {

absl::Status LearnerCoreConfig::Validate() const {
  RETURN_IF_ERROR(agent.Validate());
  RETURN_IF_ERROR(replay.Validate());
  if (!(updates_per_transition > 0.0)) {
    return absl::InvalidArgumentError("updates_per_transition must be positive");
  }
  if (initial_memory_threshold < 0) {
    return absl::InvalidArgumentError("initial_memory_threshold must be >= 0");
  }
  return absl::OkStatus();
}

absl::Status RateLimitFrom(OptionReader& r, LearnerCoreConfig* c) {
  ASSIGN_OR_RETURN(c->updates_per_transition,
                   r.Double("updates_per_transition", c->updates_per_transition, 1e-6, 1e6));
  ASSIGN_OR_RETURN(int threshold, r.Int("initial_memory_threshold", 0, 0, 1 << 30));
  c->initial_memory_threshold = threshold;
  ASSIGN_OR_RETURN(c->free_running, r.Bool("free_running", false));
  return absl::OkStatus();
}

LearnerCore::LearnerCore(const LearnerCoreConfig& config, torch::Device device)
    : config_(config),
      replay_(config.replay),
      agent_(MakeAgent(config.agent, device, config.seed)),
      rng_(config.seed ^ 0x9e3779b97f4a7c15ULL) {
  MPDQN_CHECK_OK(config.Validate());
}

absl::Status LearnerCore::InsertEpisode(const Episode& episode) {
  return replay_.InsertEpisode(episode);
}

absl::Status LearnerCore::InsertTransition(const Episode& episode, int64_t t, bool ended) {
  if (config_.agent.beta != 0.0) {
    return absl::FailedPreconditionError(
        "per-step insertion needs one-step targets (beta = 0): the Monte-Carlo return of a "
        "transition is known only when its episode ends");
  }
  return replay_.InsertTransition(episode, t, ended);
}

bool LearnerCore::ready() const {
  const int64_t start = std::max<int64_t>(config_.agent.batch_size, config_.initial_memory_threshold);
  return replay_.size() > 0 && transitions_inserted() >= start;
}

int64_t LearnerCore::UpdatesOwed() const {
  if (!ready()) return 0;
  if (config_.free_running) return 1;
  // The reference updates once per transition from the threshold on: updates allowed after
  // t transitions = floor((t − start + 1) · ratio).
  const int64_t start = std::max<int64_t>(config_.agent.batch_size, config_.initial_memory_threshold);
  const int64_t allowed = static_cast<int64_t>(
      std::floor(static_cast<double>(transitions_inserted() - start + 1) *
                 config_.updates_per_transition));
  return std::max<int64_t>(0, allowed - (updates() - base_updates_));
}

UpdateStats LearnerCore::Update() {
  replay_.Sample(config_.agent.batch_size, rng_, &batch_);
  last_ = agent_->Update(batch_);
  return last_;
}

int64_t LearnerCore::RunOwedUpdates(int64_t max) {
  int64_t n = 0;
  for (int64_t owed = UpdatesOwed(); owed > 0 && n < max; owed = UpdatesOwed()) {
    Update();
    ++n;
    if (config_.free_running) break;
  }
  return n;
}

double LearnerCore::samples_per_insert() const {
  const int64_t t = transitions_inserted();
  return t ? static_cast<double>((updates() - base_updates_) * config_.agent.batch_size) / t : 0.0;
}

}  // namespace mpdqn::learner
