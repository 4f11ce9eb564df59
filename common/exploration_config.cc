#include "common/exploration_config.h"

#include "absl/strings/str_cat.h"
#include "common/status.h"

namespace mpdqn {

double EpsilonSchedule::Value(int64_t episode) const {
  if (episode >= episodes) return final;
  return initial - (initial - final) * static_cast<double>(episode) / static_cast<double>(episodes);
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
  MPDQN_ASSIGN_OR_RETURN(c.epsilon.initial, r.Double("epsilon_initial", c.epsilon.initial, 0, 1));
  MPDQN_ASSIGN_OR_RETURN(c.epsilon.final, r.Double("epsilon_final", c.epsilon.final, 0, 1));
  MPDQN_ASSIGN_OR_RETURN(int episodes, r.Int("epsilon_episodes", 1000, 1, 1 << 30));
  c.epsilon.episodes = episodes;
  MPDQN_ASSIGN_OR_RETURN(std::string noise, r.String("param_noise", "ou"));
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
  MPDQN_ASSIGN_OR_RETURN(c.ou_theta, r.Double("ou_theta", c.ou_theta, 0, 10));
  MPDQN_ASSIGN_OR_RETURN(c.ou_sigma, r.Double("ou_sigma", c.ou_sigma, 0, 10));
  MPDQN_ASSIGN_OR_RETURN(c.ou_mu, r.Double("ou_mu", c.ou_mu, -10, 10));
  MPDQN_ASSIGN_OR_RETURN(c.ou_never_reset, r.Bool("compat_ou_never_reset", false));
  MPDQN_RETURN_IF_ERROR(c.Validate());
  return c;
}

}  // namespace mpdqn
