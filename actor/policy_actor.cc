#include "actor/policy_actor.h"

#include <torch/types.h>

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status.h"

namespace mpdqn::actor {

absl::Status PolicyActor::CheckCompatible(const nets::PolicyNetworks& policy,
                                          const v1::OpenSessionResponse& opened) {
  const v1::DomainSpec& spec = opened.spec();
  const nets::NetworkConfig& c = policy->config();
  const int obs = spec.observation_size();
  const int params = nets::ParamOffsetsOf(spec).back();
  if (obs < 1 || opened.observations_size() % obs != 0 || opened.observations_size() == 0 ||
      params != spec.parameter_size()) {
    return absl::InvalidArgumentError("the session's spec and first observations disagree");
  }
  if (c.state_size != obs || c.param_size() != spec.parameter_size() ||
      c.num_actions() != spec.actions_size()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the policy (state ", c.state_size, ", ", c.num_actions(), " actions, ", c.param_size(),
        " parameters) does not fit the domain ", spec.id(), " (", obs, ", ", spec.actions_size(),
        ", ", spec.parameter_size(), ")"));
  }
  return absl::OkStatus();
}

PolicyActor::PolicyActor(nets::PolicyNetworks policy, const v1::OpenSessionResponse& opened,
                         const ExplorationConfig& exploration, uint64_t seed)
    : policy_(std::move(policy)),
      num_envs_(opened.observations_size() / opened.spec().observation_size()),
      obs_size_(opened.spec().observation_size()),
      param_size_(opened.spec().parameter_size()),
      num_actions_(opened.spec().actions_size()),
      paddpg_(!nets::IsPdqnFamily(policy_->config().algorithm)),
      explorer_(exploration, num_envs_, nets::ParamOffsetsOf(opened.spec()), paddpg_, seed) {
  MPDQN_CHECK(policy_->config().state_size == obs_size_);
  MPDQN_CHECK(policy_->config().param_size() == param_size_);
  MPDQN_CHECK(policy_->config().num_actions() == num_actions_);
  building_.resize(num_envs_);
  actions_.resize(num_envs_);
  params_.resize(static_cast<size_t>(num_envs_) * param_size_);
  scores_.resize(static_cast<size_t>(num_envs_) * num_actions_);
  Begin(std::vector<float>(opened.observations().begin(), opened.observations().end()));
}

void PolicyActor::StartEpisode(int env, const float* observation) {
  Episode& e = building_[env];
  e = Episode();
  e.observation_size = obs_size_;
  e.parameter_size = param_size_;
  e.score_size = paddpg_ ? num_actions_ : 0;
  e.observations.assign(observation, observation + obs_size_);
}

void PolicyActor::Begin(const std::vector<float>& observations) {
  MPDQN_CHECK(static_cast<int>(observations.size()) == num_envs_ * obs_size_);
  observations_ = observations;
  for (int i = 0; i < num_envs_; ++i) StartEpisode(i, &observations_[i * obs_size_]);
}

void PolicyActor::Act(double epsilon, v1::StepRequest* request) {
  const torch::Tensor states =
      torch::from_blob(observations_.data(), {num_envs_, obs_size_}, torch::kFloat32)
          .to(policy_->parameters().front().device());
  nets::GreedyActions g = policy_->Act(states);
  const torch::Tensor actions = g.actions.to(torch::kCPU).contiguous();
  const torch::Tensor params = g.params.to(torch::kCPU).contiguous();
  const torch::Tensor values = g.values.to(torch::kCPU).contiguous();
  std::copy(params.data_ptr<float>(), params.data_ptr<float>() + params_.size(), params_.begin());
  if (paddpg_) {
    std::copy(values.data_ptr<float>(), values.data_ptr<float>() + scores_.size(), scores_.begin());
  }
  const int64_t* a = actions.data_ptr<int64_t>();
  for (int i = 0; i < num_envs_; ++i) {
    actions_[i] = static_cast<int>(a[i]);
    float* x = &params_[static_cast<size_t>(i) * param_size_];
    if (epsilon >= 0.0) explorer_.Explore(i, epsilon, &actions_[i], x, &scores_[i * num_actions_]);
  }
  request->mutable_actions()->Assign(actions_.begin(), actions_.end());
  request->mutable_params()->Assign(params_.begin(), params_.end());
}

absl::Status PolicyActor::Observe(const v1::StepResponse& r,
                                  std::vector<FinishedEpisode>* finished) {
  MPDQN_RETURN_IF_ERROR(CheckResponse(r));
  int done_index = 0;
  for (int i = 0; i < num_envs_; ++i) {
    Episode& e = building_[i];
    e.actions.push_back(actions_[i]);
    const float* x = &params_[static_cast<size_t>(i) * param_size_];
    e.params.insert(e.params.end(), x, x + param_size_);
    if (paddpg_) {
      const float* s = &scores_[static_cast<size_t>(i) * num_actions_];
      e.scores.insert(e.scores.end(), s, s + num_actions_);
    }
    e.rewards.push_back(r.rewards(i));
    const float* next = r.observations().data() + static_cast<size_t>(i) * obs_size_;
    const bool done = r.terminals(i) || r.truncations(i);
    if (!done) {
      e.observations.insert(e.observations.end(), next, next + obs_size_);
      continue;
    }
    const float* last = r.final_observations().data() + static_cast<size_t>(done_index) * obs_size_;
    ++done_index;
    e.observations.insert(e.observations.end(), last, last + obs_size_);
    e.terminal = r.terminals(i);
    finished->push_back({i, std::move(e),
                         EpisodeSummary{r.episode_returns(i), r.episode_lengths(i),
                                        r.goals_scored(i), r.end_reasons(i)}});
    explorer_.EpisodeEnded(i);
    StartEpisode(i, next);  // auto-reset: `next` is the new episode's first observation
  }
  observations_.assign(r.observations().begin(), r.observations().end());
  return absl::OkStatus();
}

absl::Status PolicyActor::CheckResponse(const v1::StepResponse& r) const {
  const int n = num_envs_;
  if (r.rewards_size() != n || r.terminals_size() != n || r.truncations_size() != n ||
      r.observations_size() != n * obs_size_) {
    return absl::InvalidArgumentError(absl::StrCat(
        "step response for ", n, " environments of ", obs_size_, " features has ",
        r.rewards_size(), " rewards, ", r.terminals_size(), " terminals, ", r.truncations_size(),
        " truncations and ", r.observations_size(), " observation values"));
  }
  int done = 0;
  for (int i = 0; i < n; ++i) {
    if (!(r.terminals(i) || r.truncations(i))) continue;
    if (done >= r.done_envs_size() || r.done_envs(done) != i) {
      return absl::InvalidArgumentError(
          absl::StrCat("step response: environment ", i, " ended but done_envs does not list it"));
    }
    ++done;
  }
  if (r.done_envs_size() != done || r.final_observations_size() != done * obs_size_) {
    return absl::InvalidArgumentError(absl::StrCat(
        "step response: ", done, " episodes ended but done_envs has ", r.done_envs_size(),
        " entries and final_observations ", r.final_observations_size(), " values"));
  }
  if (done > 0 && (r.episode_returns_size() != n || r.episode_lengths_size() != n ||
                   r.goals_scored_size() != n || r.end_reasons_size() != n)) {
    return absl::InvalidArgumentError(
        "step response: an episode ended but the per-environment summaries are incomplete");
  }
  // What reaches an episode, and so the learner, is finite (the learner refuses the rest).
  auto finite = [](const auto& values) {
    return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
  };
  if (!finite(r.observations()) || !finite(r.final_observations()) || !finite(r.rewards())) {
    return absl::InvalidArgumentError("step response: a non-finite observation or reward");
  }
  return absl::OkStatus();
}

}  // namespace mpdqn::actor
