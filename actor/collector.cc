#include "actor/collector.h"

#include "common/status.h"

namespace mpdqn::actor {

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
