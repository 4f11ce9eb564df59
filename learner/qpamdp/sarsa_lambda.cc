#include "learner/qpamdp/sarsa_lambda.h"

#include <algorithm>
#include <cmath>

namespace mpdqn::qpamdp {

SarsaLambda::SarsaLambda(const SarsaConfig& config, int num_actions, std::vector<double> shrink)
    : config_(config),
      num_actions_(num_actions),
      num_features_(static_cast<int>(shrink.size())),
      shrink_(std::move(shrink)),
      alpha_(config.alpha),
      temperature_(config.temperature),
      epsilon_(config.epsilon),
      weights_(static_cast<size_t>(num_actions) * num_features_, 0.0),
      traces_(weights_.size(), 0.0) {}

double SarsaLambda::Dot(const std::vector<double>& m, int action, const double* v) const {
  const double* row = &m[static_cast<size_t>(action) * num_features_];
  double s = 0.0;
  for (int i = 0; i < num_features_; ++i) s += row[i] * v[i];
  return s;
}

void SarsaLambda::Values(const double* phi, double* q) const {
  for (int a = 0; a < num_actions_; ++a) q[a] = Dot(weights_, a, phi);
}

int SarsaLambda::Greedy(const double* phi) const {
  std::vector<double> q(num_actions_);
  Values(phi, q.data());
  return static_cast<int>(std::max_element(q.begin(), q.end()) - q.begin());
}

int SarsaLambda::Act(const double* phi, RandomSource* rng) const {
  if (!config_.softmax) {
    if (rng->RandomSample() < epsilon_) {
      const int a = static_cast<int>(rng->RandomSample() * num_actions_);
      return std::min(a, num_actions_ - 1);
    }
    return Greedy(phi);
  }
  if (temperature_ == 0.0 || temperature_ < 1e-16) return Greedy(phi);
  std::vector<double> q(num_actions_);
  Values(phi, q.data());
  double top = -INFINITY;
  for (double& v : q) {
    v /= temperature_;
    top = std::max(top, v);
  }
  double sum = 0.0;
  for (double& v : q) {
    v = std::exp(v - top);
    sum += v;
  }
  double r = rng->RandomSample();
  for (int a = 0; a < num_actions_; ++a) {
    const double p = q[a] / sum;
    if (r < p) return a;
    r -= p;
  }
  return num_actions_ - 1;  // rounding left r ≥ the last probability
}

void SarsaLambda::Step(const double* phi, int action, double reward, const double* next_phi,
                       int next_action, bool terminal, int substeps) {
  const double decay = config_.lambda * config_.gamma;
  for (double& e : traces_) e *= decay;
  double* trace = &traces_[static_cast<size_t>(action) * num_features_];
  for (int i = 0; i < num_features_; ++i) trace[i] += phi[i];
  const double gamma =
      config_.gamma_per_substep ? std::pow(config_.gamma, substeps) : config_.gamma;
  if (config_.scale_alpha) {
    double bound = 0.0;
    for (int i = 0; i < num_features_; ++i) bound -= trace[i] * (phi[i] / shrink_[i]);
    if (!terminal) {
      const double* next_trace = &traces_[static_cast<size_t>(next_action) * num_features_];
      double b = 0.0;
      for (int i = 0; i < num_features_; ++i) b += next_trace[i] * (next_phi[i] / shrink_[i]);
      bound += gamma * b;
    }
    if (bound < 0.0) alpha_ = std::min(alpha_, 1.0 / std::abs(bound));
  }
  double delta = reward - Dot(weights_, action, phi);
  if (!terminal) delta += gamma * Dot(weights_, next_action, next_phi);
  const double step = alpha_ * delta;
  for (int a = 0; a < num_actions_; ++a) {
    double* w = &weights_[static_cast<size_t>(a) * num_features_];
    const double* e = &traces_[static_cast<size_t>(a) * num_features_];
    for (int i = 0; i < num_features_; ++i) w[i] += step * e[i] / shrink_[i];
  }
}

void SarsaLambda::StartEpisode() { std::fill(traces_.begin(), traces_.end(), 0.0); }

void SarsaLambda::EndEpisode() {
  if (config_.softmax) {
    temperature_ *= config_.cooling;
  } else {
    epsilon_ *= config_.cooling;
  }
}

}  // namespace mpdqn::qpamdp
