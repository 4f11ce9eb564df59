// Sarsa(λ) with linear function approximation over a feature basis, as the reference's
// agents/sarsa_lambda.py: accumulating traces, per-feature step sizes α/shrink, the adaptive
// step size of Dabney & Barto (2012) ("alpha scaling": α never increases), softmax action
// selection with a temperature that cools per episode (or ε-greedy with a decaying ε).
#pragma once

#include <vector>

#include "common/numpy_random.h"

namespace mpdqn::qpamdp {

struct SarsaConfig {
  double alpha = 0.01;
  double gamma = 0.99;
  double lambda = 0.7;
  bool softmax = true;       // false: ε-greedy
  double temperature = 1.0;  // softmax; ≤ 1e-16 is greedy
  double epsilon = 0.1;      // ε-greedy
  double cooling = 0.996;    // temperature (or ε) × cooling at each episode's end
  bool scale_alpha = true;
  // γ^substeps between one action and the next (the reference's gamma_step_adjust); the
  // traces still decay by λ·γ.
  bool gamma_per_substep = false;
};

class SarsaLambda {
 public:
  SarsaLambda(const SarsaConfig& config, int num_actions, std::vector<double> shrink);

  int num_actions() const { return num_actions_; }
  int num_features() const { return num_features_; }
  // Q(·, a) = w_a · φ for every action.
  void Values(const double* phi, double* q) const;
  // The first action of highest value (NumPy's argmax).
  int Greedy(const double* phi) const;
  // An action by the exploration policy (softmax or ε-greedy), drawing from `rng`.
  int Act(const double* phi, RandomSource* rng) const;
  // One Sarsa(λ) update for (s, a, r, s', a'); `terminal`: no bootstrap from s'.
  void Step(const double* phi, int action, double reward, const double* next_phi,
            int next_action, bool terminal, int substeps);
  void StartEpisode();  // clears the traces
  void EndEpisode();    // cools the temperature (softmax) or ε

  double alpha() const { return alpha_; }
  double temperature() const { return temperature_; }
  double epsilon() const { return epsilon_; }
  void set_temperature(double t) { temperature_ = t; }
  void set_epsilon(double e) { epsilon_ = e; }
  const std::vector<double>& weights() const { return weights_; }  // actions × features
  std::vector<double>& mutable_weights() { return weights_; }
  const std::vector<double>& traces() const { return traces_; }

 private:
  double Dot(const std::vector<double>& m, int action, const double* v) const;

  SarsaConfig config_;
  int num_actions_, num_features_;
  std::vector<double> shrink_;
  double alpha_, temperature_, epsilon_;
  std::vector<double> weights_, traces_;
};

}  // namespace mpdqn::qpamdp
