#include "actor/collector.h"

#include "common/status.h"

namespace mpdqn::actor {

EpisodeQuota EpisodeQuota::PerEnvironment(int num_envs, int64_t n) {
  std::vector<int64_t> per_env(static_cast<size_t>(std::max(num_envs, 1)));
  const int64_t e = static_cast<int64_t>(per_env.size());
  for (int64_t i = 0; i < e; ++i) per_env[i] = n / e + (i < n % e);
  return EpisodeQuota(n, std::move(per_env));
}

bool EpisodeQuota::Take(int env) {
  if (left_ == 0) return false;
  if (!per_env_.empty()) {
    if (env < 0 || static_cast<size_t>(env) >= per_env_.size() || per_env_[env] == 0) {
      return false;
    }
    --per_env_[env];
  }
  if (left_ > 0) --left_;
  ++taken_;
  return true;
}

absl::Status Collector::Step(const v1::StepRequest& request, EpisodeQuota* quota,
                             std::vector<FinishedEpisode>* finished) {
  finished->clear();
  RETURN_IF_ERROR(env_->Step(request, &response_));
  steps_ += actor_->num_envs();
  RETURN_IF_ERROR(actor_->Observe(response_, finished));
  for (FinishedEpisode& f : *finished) {
    f.counted = quota->Take(f.env);
    f.policy_version = policy_version_;
  }
  return absl::OkStatus();
}

}  // namespace mpdqn::actor
