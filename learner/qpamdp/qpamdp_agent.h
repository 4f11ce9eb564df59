// Q-PAMDP (Masson, Ranchod & Konidaris 2016) as the reference's agents/qpamdp.py runs it: the
// discrete action by Sarsa(λ) over a Fourier basis, each action's parameters by a Gaussian
// policy linear in [1, selected state variables], improved by episodic natural actor-critic;
// learning alternates an initial Sarsa phase, κ eNAC updates of N rollouts each (greedy
// discrete policy, Sarsa frozen), and discrete re-exploration phases (Sarsa again, its
// exploration restarted). On-policy and per step: no replay memory, no networks, no torch.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/numpy_random.h"
#include "common/options.h"
#include "learner/qpamdp/basis.h"
#include "learner/qpamdp/sarsa_lambda.h"

namespace mpdqn::qpamdp {

// What the agent needs of a domain: observation bounds and each action's parameter count.
struct DomainShape {
  std::vector<double> observation_low, observation_high;
  std::vector<int> param_counts;  // per action; the flat parameter vector is their concatenation
  int observation_size() const { return static_cast<int>(observation_low.size()); }
  int parameter_size() const;
};

struct QpamdpConfig {
  // The discrete policy.
  std::string sarsa_basis = "fourier";  // fourier | goal_custom
  std::vector<int> sarsa_features;      // observation variables (all when empty)
  int sarsa_order = 3;
  SarsaConfig sarsa;
  // The parameter policies, per action.
  std::vector<std::vector<int>> param_features;  // observation variables of [1, s...]
  std::vector<double> param_variance;            // see ParameterPolicy::Sample
  // Initial weights, row-major (parameters × features); all zero where empty.
  std::vector<std::vector<double>> param_init;
  // eNAC and the alternation.
  double enac_alpha = 0.01;
  int enac_rollouts = 50;  // N
  int enac_updates = 180;  // κ per cycle
  bool enac_normalise = false;
  int phi0_feature = -1;  // φ0(s0) = [1] (−1), or [1, s_f, s_f²]
  int64_t initial_sarsa_episodes = 10000;
  int64_t relearn_episodes = 1000;

  // Reads every Q-PAMDP key (deploy/configs/README.md, "Q-PAMDP") from `r`.
  static absl::StatusOr<QpamdpConfig> From(OptionReader& r, const DomainShape& shape);
};

enum class Phase { kSarsa, kEnac, kRelearn };
const char* PhaseName(Phase p);

// Which phase training episode `episode` (0-based) belongs to.
Phase PhaseOf(const QpamdpConfig& c, int64_t episode);

// The Gaussian parameter policies: mean_a(s) = W_a · [1, s_{features_a}].
class ParameterPolicy {
 public:
  ParameterPolicy(const QpamdpConfig& c, const DomainShape& shape);
  int size() const { return static_cast<int>(weights_.size()); }  // |θ|
  const std::vector<double>& weights() const { return weights_; }
  std::vector<double>& mutable_weights() { return weights_; }
  // The mean parameters of action a in s (param_counts[a] values).
  void Mean(int action, const float* observation, double* mean) const;
  // A draw as the reference's _gaussian_policy: one parameter: normal(mean, variance), so
  // `variance` is the standard deviation; several: multivariate_normal(mean, variance·I),
  // standard deviation √variance. Variance 0: the mean.
  void Sample(int action, const float* observation, RandomSource* rng, double* out) const;
  // Adds ∇θ log π(param | s, a) as the reference computes it, (param − mean) ⊗ φ / variance,
  // into grad (size() values; only action a's block changes).
  void AddLogGradient(int action, const float* observation, const double* param,
                      double* grad) const;
  int offset(int action) const { return offsets_[action]; }
  int count(int action) const { return counts_[action]; }

 private:
  void MeanOf(int action, const double* features, double* mean) const;  // features of action

  std::vector<LinearBasis> bases_;
  std::vector<int> counts_, offsets_;
  std::vector<double> variance_;
  std::vector<double> weights_;
};

struct EpisodeFeedback {
  bool enac_updated = false;  // this episode completed an eNAC update
  double gradient_norm = 0.0;
};

class QpamdpAgent {
 public:
  static absl::StatusOr<std::unique_ptr<QpamdpAgent>> Create(const QpamdpConfig& c,
                                                              const DomainShape& shape,
                                                              uint64_t seed);

  // The episode protocol of the reference's _rollout: BeginEpisode(first observation) → the
  // first action; then per step Parameters(...) for the env, Observe(...) → the next action;
  // EndEpisode() when the episode ended. `episode` is the 0-based training episode.
  int BeginEpisode(int64_t episode, const float* observation);
  void Parameters(float* params);  // the flat parameter vector (chosen action's block set)
  int Observe(const float* next_observation, double reward, bool done, int substeps);
  absl::StatusOr<EpisodeFeedback> EndEpisode();

  // Greedy: the highest-valued action and its mean parameters (evaluation).
  int GreedyAction(const float* observation) const;
  void GreedyParameters(const float* observation, int action, float* params) const;

  Phase phase() const { return phase_; }
  int64_t enac_updates() const { return enac_updates_; }
  int64_t sarsa_steps() const { return sarsa_steps_; }
  const SarsaLambda& sarsa() const { return *sarsa_; }
  SarsaLambda& mutable_sarsa() { return *sarsa_; }
  const ParameterPolicy& parameters() const { return policy_; }
  ParameterPolicy& mutable_parameters() { return policy_; }
  const FourierBasis& basis() const { return basis_; }
  double exploration() const;  // the temperature (softmax) or ε in force

 private:
  QpamdpAgent(const QpamdpConfig& c, const DomainShape& shape, FourierBasis basis);

  QpamdpConfig config_;
  DomainShape shape_;
  FourierBasis basis_;
  std::unique_ptr<SarsaLambda> sarsa_;
  ParameterPolicy policy_;
  NumpyRandomState discrete_rng_, parameter_rng_;

  Phase phase_ = Phase::kSarsa;
  bool started_ = false;
  std::vector<float> state_;
  std::vector<double> phi_, next_phi_, param_;
  int action_ = 0;
  double episode_return_ = 0.0;
  std::vector<double> log_grad_, phi0_;
  std::vector<double> psi_, returns_;  // the rollouts of the eNAC update in progress
  int64_t enac_updates_ = 0, sarsa_steps_ = 0;
};

}  // namespace mpdqn::qpamdp
