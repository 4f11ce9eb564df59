#include "env_server/domains/vector_env.h"

#include "absl/strings/str_cat.h"
#include "common/status.h"
#include "env_server/domains/registry.h"
#include "common/seeds.h"

namespace mpdqn::domains {

absl::Status VectorEnvConfig::Validate() const {
  if (domain.empty()) return absl::InvalidArgumentError("no domain given");
  if (num_envs < 1) {
    return absl::InvalidArgumentError(absl::StrCat("num_envs must be >= 1, got ", num_envs));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<VectorEnv>> VectorEnv::Create(const VectorEnvConfig& config) {
  MPDQN_RETURN_IF_ERROR(config.Validate());
  std::unique_ptr<VectorEnv> v(new VectorEnv());
  for (int i = 0; i < config.num_envs; ++i) {
    MPDQN_ASSIGN_OR_RETURN(std::unique_ptr<Domain> d,
                     DomainRegistry::Global().Create(config.domain, config.options));
    d->Seed(seeds::VectorEnvSeed(config.seed, i));
    v->envs_.push_back(std::move(d));
  }
  v->auto_reset_ = config.auto_reset;
  v->episode_return_.assign(config.num_envs, 0.0);
  v->episode_length_.assign(config.num_envs, 0);
  v->needs_reset_.assign(config.num_envs, true);
  v->scratch_.resize(v->observation_size());
  return v;
}

void VectorEnv::ResetAll(float* observations) {
  const int n = observation_size();
  for (int i = 0; i < num_envs(); ++i) {
    envs_[i]->Reset(scratch_.data());
    for (int j = 0; j < n; ++j) observations[i * n + j] = static_cast<float>(scratch_[j]);
    episode_return_[i] = 0.0;
    episode_length_[i] = 0;
    needs_reset_[i] = false;
  }
}

absl::Status VectorEnv::CheckResetIndices(absl::Span<const int> indices) const {
  if (indices.size() > static_cast<size_t>(num_envs())) {
    return absl::InvalidArgumentError(absl::StrCat(indices.size(), " reset indices for ",
                                                   num_envs(), " environments"));
  }
  std::vector<bool> seen(num_envs(), false);
  for (int i : indices) {
    if (i < 0 || i >= num_envs()) {
      return absl::InvalidArgumentError(
          absl::StrCat("environment index ", i, " is outside [0, ", num_envs(), ")"));
    }
    if (seen[i]) {
      return absl::InvalidArgumentError(absl::StrCat("environment index ", i, " is repeated"));
    }
    seen[i] = true;
  }
  return absl::OkStatus();
}

absl::Status VectorEnv::Reset(absl::Span<const int> indices, float* observations) {
  MPDQN_RETURN_IF_ERROR(CheckResetIndices(indices));
  const int n = observation_size();
  for (size_t k = 0; k < indices.size(); ++k) {
    const int i = indices[k];
    envs_[i]->Reset(scratch_.data());
    for (int j = 0; j < n; ++j) observations[k * n + j] = static_cast<float>(scratch_[j]);
    episode_return_[i] = 0.0;
    episode_length_[i] = 0;
    needs_reset_[i] = false;
  }
  return absl::OkStatus();
}

absl::Status VectorEnv::Step(absl::Span<const int> actions, absl::Span<const float> params,
                             float* observations, float* final_observations, EnvStep* results,
                             std::string* error_kind) {
  const int num = num_envs();
  const int p = spec().parameter_size();
  if (static_cast<int>(actions.size()) != num) {
    if (error_kind) *error_kind = "wrong_action_count";
    return absl::InvalidArgumentError(
        absl::StrCat("expected ", num, " actions (one per environment), got ", actions.size()));
  }
  if (static_cast<int>(params.size()) != num * p) {
    if (error_kind) *error_kind = "wrong_parameter_count";
    return absl::InvalidArgumentError(absl::StrCat("expected ", num * p, " parameters (", num,
                                                   " × ", p, "), got ", params.size()));
  }
  for (int i = 0; i < num; ++i) {
    absl::Status s = ValidateAction(spec(), actions[i], params.data() + i * p, p, error_kind);
    if (!s.ok()) return absl::InvalidArgumentError(absl::StrCat("environment ", i, ": ", s.message()));
    if (needs_reset_[i] && !auto_reset_) {
      if (error_kind) *error_kind = "step_after_episode_end";
      return absl::FailedPreconditionError(
          absl::StrCat("environment ", i, " finished its episode; reset it first"));
    }
  }
  const int n = observation_size();
  for (int i = 0; i < num; ++i) {
    if (needs_reset_[i]) {  // auto-reset mode, never started
      envs_[i]->Reset(scratch_.data());
      episode_return_[i] = 0.0;
      episode_length_[i] = 0;
      needs_reset_[i] = false;
    }
    EnvStep& r = results[i];
    r.outcome = envs_[i]->Step(actions[i], params.data() + i * p, scratch_.data());
    episode_return_[i] += r.outcome.reward;
    ++episode_length_[i];
    r.episode_return = episode_return_[i];
    r.episode_length = episode_length_[i];
    float* obs = observations + i * n;
    for (int j = 0; j < n; ++j) obs[j] = static_cast<float>(scratch_[j]);
    if (r.outcome.done()) {
      if (final_observations) {
        for (int j = 0; j < n; ++j) final_observations[i * n + j] = obs[j];
      }
      if (auto_reset_) {
        envs_[i]->Reset(scratch_.data());
        for (int j = 0; j < n; ++j) obs[j] = static_cast<float>(scratch_[j]);
        episode_return_[i] = 0.0;
        episode_length_[i] = 0;
      } else {
        needs_reset_[i] = true;
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace mpdqn::domains
