#include "actor/exploration.h"

#include "absl/strings/str_cat.h"
#include "common/status.h"

namespace mpdqn::actor {

const std::vector<double>& OrnsteinUhlenbeck::Sample(std::mt19937_64& rng) {
  for (double& x : x_) x = x + theta_ * (mu_ - x) + sigma_ * normal_(rng);
  return x_;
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
