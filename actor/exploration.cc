#include "actor/exploration.h"

#include "absl/strings/str_cat.h"
#include "common/status.h"

namespace mpdqn::actor {

double EpsilonSchedule::Value(int64_t episode) const {
  if (episode >= episodes) return final;
  return initial - (initial - final) * static_cast<double>(episode) / static_cast<double>(episodes);
}

const std::vector<double>& OrnsteinUhlenbeck::Sample(std::mt19937_64& rng) {
  for (double& x : x_) x = x + theta_ * (mu_ - x) + sigma_ * normal_(rng);
  return x_;
}

absl::Status ExplorationConfig::Validate() const {
  if (!(epsilon.initial >= 0 && epsilon.initial <= 1 && epsilon.final >= 0 && epsilon.final <= 1)) {
    return absl::InvalidArgumentError("epsilon values must be in [0, 1]");
  }
  if (epsilon.episodes < 1) return absl::InvalidArgumentError("epsilon_episodes must be >= 1");
  if (ou_sigma < 0 || ou_theta < 0) return absl::InvalidArgumentError("OU theta/sigma must be >= 0");
  return absl::OkStatus();
}

absl::StatusOr<ExplorationConfig> ExplorationConfigFrom(OptionReader& r) {
  ExplorationConfig c;
  ASSIGN_OR_RETURN(c.epsilon.initial, r.Double("epsilon_initial", c.epsilon.initial, 0, 1));
  ASSIGN_OR_RETURN(c.epsilon.final, r.Double("epsilon_final", c.epsilon.final, 0, 1));
  ASSIGN_OR_RETURN(int episodes, r.Int("epsilon_episodes", 1000, 1, 1 << 30));
  c.epsilon.episodes = episodes;
  ASSIGN_OR_RETURN(std::string noise, r.String("param_noise", "ou"));
  if (noise == "ou") {
    c.param_noise = ParamNoise::kOrnsteinUhlenbeck;
  } else if (noise == "uniform") {
    c.param_noise = ParamNoise::kUniform;
  } else if (noise == "none") {
    c.param_noise = ParamNoise::kNone;
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("param_noise '", noise, "' is not one of ou, uniform, none"));
  }
  ASSIGN_OR_RETURN(c.ou_theta, r.Double("ou_theta", c.ou_theta, 0, 10));
  ASSIGN_OR_RETURN(c.ou_sigma, r.Double("ou_sigma", c.ou_sigma, 0, 10));
  ASSIGN_OR_RETURN(c.ou_mu, r.Double("ou_mu", c.ou_mu, -10, 10));
  ASSIGN_OR_RETURN(c.ou_never_reset, r.Bool("compat_ou_never_reset", false));
  RETURN_IF_ERROR(c.Validate());
  return c;
}

Explorer::Explorer(const ExplorationConfig& config, int num_envs, std::vector<int> param_offsets,
                   bool paddpg, uint64_t seed)
    : config_(config), offsets_(std::move(param_offsets)), paddpg_(paddpg), rng_(seed) {
  MPDQN_CHECK(offsets_.size() >= 3);
  if (config.param_noise == ParamNoise::kOrnsteinUhlenbeck) {
    ou_.assign(num_envs, OrnsteinUhlenbeck(offsets_.back(), config.ou_theta, config.ou_sigma,
                                           config.ou_mu));
  }
}

void Explorer::Explore(int env, double epsilon, int* action, float* params, float* scores) {
  const int k = static_cast<int>(offsets_.size()) - 1;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  if (epsilon > 0.0 && unit(rng_) < epsilon) {
    if (paddpg_) {
      int best = 0;
      for (int a = 0; a < k; ++a) {
        scores[a] = static_cast<float>(unit(rng_));
        if (scores[a] > scores[best]) best = a;
      }
      *action = best;
    } else {
      *action = std::uniform_int_distribution<int>(0, k - 1)(rng_);
    }
    if (config_.param_noise == ParamNoise::kUniform) {
      for (int j = 0; j < offsets_.back(); ++j) params[j] = uniform(rng_);
    }
  }
  if (!ou_.empty()) {
    const std::vector<double>& n = ou_[env].Sample(rng_);
    for (int j = offsets_[*action]; j < offsets_[*action + 1]; ++j) {
      params[j] = static_cast<float>(params[j] + n[j]);
    }
  }
}

void Explorer::EpisodeEnded(int env) {
  if (!ou_.empty() && !config_.ou_never_reset) ou_[env].Reset();
}

}  // namespace mpdqn::actor
