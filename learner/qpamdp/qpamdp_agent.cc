#include "learner/qpamdp/qpamdp_agent.h"

#include <cmath>
#include <numeric>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "common/status.h"
#include "learner/qpamdp/enac.h"

namespace mpdqn::qpamdp {
namespace {

absl::Status KeyError(const std::string& key, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat("option '", key, "': ", what));
}

// "a, b, c" → numbers; "" → none.
template <typename T>
absl::StatusOr<std::vector<T>> Numbers(const std::string& key, absl::string_view text) {
  std::vector<T> out;
  for (absl::string_view part : absl::StrSplit(text, ',', absl::SkipWhitespace())) {
    part = absl::StripAsciiWhitespace(part);
    T v;
    bool ok;
    if constexpr (std::is_same_v<T, int>) {
      ok = absl::SimpleAtoi(part, &v);
    } else {
      ok = absl::SimpleAtod(part, &v) && std::isfinite(v);
    }
    if (!ok) return KeyError(key, absl::StrCat("'", part, "' is not a number"));
    out.push_back(v);
  }
  return out;
}

// "g1; g2; ..." → groups, one per action (a single group applies to every action).
template <typename T>
absl::StatusOr<std::vector<std::vector<T>>> Groups(const std::string& key,
                                                   const std::string& text, int actions) {
  std::vector<std::vector<T>> out;
  for (absl::string_view g : absl::StrSplit(text, ';')) {
    MPDQN_ASSIGN_OR_RETURN(std::vector<T> v, Numbers<T>(key, g));
    out.push_back(std::move(v));
  }
  if (out.size() == 1 && actions > 1) out.assign(actions, out[0]);
  if (static_cast<int>(out.size()) != actions) {
    return KeyError(key, absl::StrCat(out.size(), " groups (separated by ';') for ", actions,
                                      " actions"));
  }
  return out;
}

absl::Status CheckIndices(const std::string& key, const std::vector<int>& index, int size) {
  for (int i : index) {
    if (i < 0 || i >= size) {
      return KeyError(key, absl::StrCat("observation variable ", i, " outside [0, ", size, ")"));
    }
  }
  return absl::OkStatus();
}

std::vector<int> All(int n) {
  std::vector<int> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

}  // namespace

int DomainShape::parameter_size() const {
  return std::accumulate(param_counts.begin(), param_counts.end(), 0);
}

const char* PhaseName(Phase p) {
  switch (p) {
    case Phase::kSarsa: return "sarsa";
    case Phase::kEnac: return "enac";
    case Phase::kRelearn: return "relearn";
  }
  return "?";
}

absl::StatusOr<QpamdpConfig> QpamdpConfig::From(OptionReader& r, const DomainShape& shape) {
  QpamdpConfig c;
  const int obs = shape.observation_size();
  const int actions = static_cast<int>(shape.param_counts.size());
  if (obs < 1 || actions < 1) return absl::InvalidArgumentError("Q-PAMDP: empty domain");
  MPDQN_ASSIGN_OR_RETURN(c.sarsa_basis, r.String("sarsa_basis", "fourier"));
  if (c.sarsa_basis != "fourier" && c.sarsa_basis != "goal_custom") {
    return KeyError("sarsa_basis", "expected fourier or goal_custom");
  }
  MPDQN_ASSIGN_OR_RETURN(std::string features, r.String("sarsa_features", "all"));
  if (features == "all") {
    c.sarsa_features = All(obs);
  } else {
    MPDQN_ASSIGN_OR_RETURN(c.sarsa_features, Numbers<int>("sarsa_features", features));
  }
  if (c.sarsa_features.empty()) return KeyError("sarsa_features", "no variables");
  MPDQN_RETURN_IF_ERROR(CheckIndices("sarsa_features", c.sarsa_features, obs));
  MPDQN_ASSIGN_OR_RETURN(c.sarsa_order, r.Int("sarsa_order", 3, 0, 63));
  SarsaConfig& s = c.sarsa;
  MPDQN_ASSIGN_OR_RETURN(s.alpha, r.Double("sarsa_alpha", s.alpha, 0.0, 1e6));
  MPDQN_ASSIGN_OR_RETURN(s.gamma, r.Double("sarsa_gamma", s.gamma, 0.0, 1.0));
  MPDQN_ASSIGN_OR_RETURN(s.lambda, r.Double("sarsa_lambda", s.lambda, 0.0, 1.0));
  MPDQN_ASSIGN_OR_RETURN(std::string policy, r.String("sarsa_policy", "softmax"));
  if (policy != "softmax" && policy != "epsilon_greedy") {
    return KeyError("sarsa_policy", "expected softmax or epsilon_greedy");
  }
  s.softmax = policy == "softmax";
  MPDQN_ASSIGN_OR_RETURN(s.temperature, r.Double("sarsa_temperature", s.temperature, 0.0, 1e6));
  MPDQN_ASSIGN_OR_RETURN(s.epsilon, r.Double("sarsa_epsilon", s.epsilon, 0.0, 1.0));
  MPDQN_ASSIGN_OR_RETURN(s.cooling, r.Double("sarsa_cooling", s.cooling, 0.0, 1.0));
  MPDQN_ASSIGN_OR_RETURN(s.scale_alpha, r.Bool("sarsa_scale_alpha", s.scale_alpha));
  MPDQN_ASSIGN_OR_RETURN(s.gamma_per_substep, r.Bool("sarsa_gamma_per_substep", s.gamma_per_substep));

  MPDQN_ASSIGN_OR_RETURN(std::string pf, r.String("param_features", "all"));
  if (pf == "all") {
    c.param_features.assign(actions, All(obs));
  } else {
    MPDQN_ASSIGN_OR_RETURN(c.param_features, Groups<int>("param_features", pf, actions));
    for (const auto& g : c.param_features) {
      MPDQN_RETURN_IF_ERROR(CheckIndices("param_features", g, obs));
    }
  }
  MPDQN_ASSIGN_OR_RETURN(std::string pv, r.String("param_variance", "0.0001"));
  MPDQN_ASSIGN_OR_RETURN(auto variance, Groups<double>("param_variance", pv, actions));
  for (const auto& g : variance) {
    if (g.size() != 1 || g[0] < 0.0) {
      return KeyError("param_variance", "one value >= 0 per action");
    }
    c.param_variance.push_back(g[0]);
  }
  MPDQN_ASSIGN_OR_RETURN(std::string pi, r.String("param_init", ""));
  c.param_init.assign(actions, {});
  if (!pi.empty()) {
    MPDQN_ASSIGN_OR_RETURN(auto init, Groups<double>("param_init", pi, actions));
    for (int a = 0; a < actions; ++a) {
      const size_t dims = shape.param_counts[a];
      const size_t feats = c.param_features[a].size() + 1;
      if (init[a].empty()) continue;
      if (init[a].size() == dims) {  // the bias column
        c.param_init[a].assign(dims * feats, 0.0);
        for (size_t d = 0; d < dims; ++d) c.param_init[a][d * feats] = init[a][d];
      } else if (init[a].size() == dims * feats) {
        c.param_init[a] = init[a];
      } else {
        return KeyError("param_init",
                        absl::StrCat("action ", a, ": ", init[a].size(), " values; expected ", dims,
                                     " (the biases) or ", dims * feats, " (", dims, " × ", feats,
                                     ", row-major)"));
      }
    }
  }
  MPDQN_ASSIGN_OR_RETURN(c.enac_alpha, r.Double("enac_alpha", c.enac_alpha, 0.0, 1e6));
  MPDQN_ASSIGN_OR_RETURN(c.enac_rollouts, r.Int("enac_rollouts", c.enac_rollouts, 1, 100000));
  MPDQN_ASSIGN_OR_RETURN(c.enac_updates, r.Int("enac_updates", c.enac_updates, 0, 1 << 24));
  MPDQN_ASSIGN_OR_RETURN(c.enac_normalise, r.Bool("enac_normalise", c.enac_normalise));
  MPDQN_ASSIGN_OR_RETURN(std::string phi0, r.String("enac_phi0", "bias"));
  if (phi0 != "bias") {
    absl::string_view v = phi0;
    int f;
    if (!absl::ConsumePrefix(&v, "quadratic:") || !absl::SimpleAtoi(v, &f) || f < 0 || f >= obs) {
      return KeyError("enac_phi0", absl::StrCat("expected bias or quadratic:<variable in [0, ",
                                                obs, ")>"));
    }
    c.phi0_feature = f;
  }
  MPDQN_ASSIGN_OR_RETURN(int initial, r.Int("initial_sarsa_episodes", 10000, 0, 1 << 30));
  MPDQN_ASSIGN_OR_RETURN(int relearn, r.Int("relearn_episodes", 1000, 0, 1 << 30));
  c.initial_sarsa_episodes = initial;
  c.relearn_episodes = relearn;
  if (c.enac_updates == 0 && c.relearn_episodes == 0) {
    return absl::InvalidArgumentError(
        "Q-PAMDP: enac_updates and relearn_episodes are both 0 (nothing after the first phase)");
  }
  return c;
}

Phase PhaseOf(const QpamdpConfig& c, int64_t episode) {
  if (episode < c.initial_sarsa_episodes) return Phase::kSarsa;
  const int64_t enac = static_cast<int64_t>(c.enac_updates) * c.enac_rollouts;
  const int64_t pos = (episode - c.initial_sarsa_episodes) % (enac + c.relearn_episodes);
  return pos < enac ? Phase::kEnac : Phase::kRelearn;
}

ParameterPolicy::ParameterPolicy(const QpamdpConfig& c, const DomainShape& shape)
    : counts_(shape.param_counts), variance_(c.param_variance) {
  int offset = 0;
  for (size_t a = 0; a < counts_.size(); ++a) {
    bases_.emplace_back(c.param_features[a]);
    offsets_.push_back(offset);
    const int block = counts_[a] * bases_[a].size();
    for (int i = 0; i < block; ++i) {
      weights_.push_back(c.param_init[a].empty() ? 0.0 : c.param_init[a][i]);
    }
    offset += block;
  }
}

void ParameterPolicy::Mean(int action, const float* observation, double* mean) const {
  const LinearBasis& b = bases_[action];
  double f[256];
  std::vector<double> big;
  double* fs = f;
  if (b.size() > 256) {
    big.resize(b.size());
    fs = big.data();
  }
  b.Compute(observation, fs);
  MeanOf(action, fs, mean);
}

void ParameterPolicy::MeanOf(int action, const double* features, double* mean) const {
  const int n = bases_[action].size();
  const double* w = &weights_[offsets_[action]];
  for (int d = 0; d < counts_[action]; ++d) {
    double m = 0.0;
    for (int i = 0; i < n; ++i) m += w[d * n + i] * features[i];
    mean[d] = m;
  }
}

void ParameterPolicy::Sample(int action, const float* observation, RandomSource* rng,
                             double* out) const {
  Mean(action, observation, out);
  const double v = variance_[action];
  if (v == 0.0) return;
  const int dims = counts_[action];
  const double scale = dims > 1 ? std::sqrt(v) : v;
  for (int d = 0; d < dims; ++d) out[d] = rng->Normal(out[d], scale);
}

void ParameterPolicy::AddLogGradient(int action, const float* observation, const double* param,
                                     double* grad) const {
  const LinearBasis& b = bases_[action];
  std::vector<double> f(b.size()), mean(counts_[action]);
  b.Compute(observation, f.data());
  MeanOf(action, f.data(), mean.data());
  double* g = &grad[offsets_[action]];
  for (int d = 0; d < counts_[action]; ++d) {
    const double diff = param[d] - mean[d];
    for (int i = 0; i < b.size(); ++i) g[d * b.size() + i] += diff * (f[i] / variance_[action]);
  }
}

absl::StatusOr<std::unique_ptr<QpamdpAgent>> QpamdpAgent::Create(const QpamdpConfig& c,
                                                                 const DomainShape& shape,
                                                                 uint64_t seed) {
  if (static_cast<int>(shape.observation_low.size()) != shape.observation_size() ||
      shape.observation_high.size() != shape.observation_low.size()) {
    return absl::InvalidArgumentError("Q-PAMDP: observation bounds do not match its size");
  }
  std::vector<double> low, high;
  for (int i : c.sarsa_features) {
    low.push_back(shape.observation_low[i]);
    high.push_back(shape.observation_high[i]);
  }
  absl::StatusOr<FourierBasis> basis =
      c.sarsa_basis == "goal_custom"
          ? FourierBasis::GoalCustom(c.sarsa_features, low, high)
          : FourierBasis::Full(c.sarsa_features, low, high, c.sarsa_order);
  if (!basis.ok()) return basis.status();
  for (double v : c.param_variance) {
    if (!(v > 0.0)) {
      return absl::InvalidArgumentError(
          "Q-PAMDP: param_variance must be > 0 for training (the log-gradient divides by it)");
    }
  }
  auto agent = std::unique_ptr<QpamdpAgent>(new QpamdpAgent(c, shape, *std::move(basis)));
  agent->discrete_rng_.SeedByArray({static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32), 1});
  agent->parameter_rng_.SeedByArray({static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32), 2});
  return agent;
}

QpamdpAgent::QpamdpAgent(const QpamdpConfig& c, const DomainShape& shape, FourierBasis basis)
    : config_(c),
      shape_(shape),
      basis_(std::move(basis)),
      sarsa_(std::make_unique<SarsaLambda>(c.sarsa, static_cast<int>(shape.param_counts.size()),
                                           basis_.shrink())),
      policy_(c, shape),
      state_(shape.observation_size()),
      phi_(basis_.size()),
      next_phi_(basis_.size()),
      log_grad_(policy_.size()) {}

double QpamdpAgent::exploration() const {
  return config_.sarsa.softmax ? sarsa_->temperature() : sarsa_->epsilon();
}

int QpamdpAgent::BeginEpisode(int64_t episode, const float* observation) {
  const Phase next = PhaseOf(config_, episode);
  if (!started_ || next != phase_) {
    if (next == Phase::kEnac) {  // learn(): the discrete policy turns greedy
      sarsa_->set_temperature(0.0);
      sarsa_->set_epsilon(0.0);
    } else if (next == Phase::kRelearn) {  // and explores again
      sarsa_->set_temperature(1.0);
      sarsa_->set_epsilon(1.0);
    }
    phase_ = next;
    started_ = true;
  }
  std::copy(observation, observation + shape_.observation_size(), state_.begin());
  basis_.Compute(observation, phi_.data());
  action_ = sarsa_->Act(phi_.data(), &discrete_rng_);
  if (phase_ != Phase::kEnac) sarsa_->StartEpisode();
  episode_return_ = 0.0;
  std::fill(log_grad_.begin(), log_grad_.end(), 0.0);
  phi0_ = {1.0};
  if (config_.phi0_feature >= 0) {
    const double y = observation[config_.phi0_feature];
    phi0_ = {1.0, y, y * y};
  }
  return action_;
}

void QpamdpAgent::Parameters(float* params) {
  std::fill(params, params + shape_.parameter_size(), 0.0f);
  param_.resize(policy_.count(action_));
  policy_.Sample(action_, state_.data(), &parameter_rng_, param_.data());
  int flat = 0;
  for (int a = 0; a < action_; ++a) flat += shape_.param_counts[a];
  for (size_t d = 0; d < param_.size(); ++d) params[flat + d] = static_cast<float>(param_[d]);
  if (phase_ == Phase::kEnac) {
    policy_.AddLogGradient(action_, state_.data(), param_.data(), log_grad_.data());
  }
}

int QpamdpAgent::Observe(const float* next_observation, double reward, bool done, int substeps) {
  basis_.Compute(next_observation, next_phi_.data());
  const int next_action = sarsa_->Act(next_phi_.data(), &discrete_rng_);
  if (phase_ != Phase::kEnac) {
    sarsa_->Step(phi_.data(), action_, reward, next_phi_.data(), next_action, done, substeps);
    ++sarsa_steps_;
  }
  episode_return_ += reward;
  std::copy(next_observation, next_observation + shape_.observation_size(), state_.begin());
  std::swap(phi_, next_phi_);
  action_ = next_action;
  return next_action;
}

absl::StatusOr<EpisodeFeedback> QpamdpAgent::EndEpisode() {
  EpisodeFeedback f;
  if (phase_ != Phase::kEnac) {
    sarsa_->EndEpisode();
    return f;
  }
  psi_.insert(psi_.end(), log_grad_.begin(), log_grad_.end());
  psi_.insert(psi_.end(), phi0_.begin(), phi0_.end());
  returns_.push_back(episode_return_);
  if (static_cast<int>(returns_.size()) < config_.enac_rollouts) return f;
  const int rollouts = static_cast<int>(returns_.size());
  absl::StatusOr<std::vector<double>> grad =
      EnacGradient(psi_, rollouts, policy_.size(), static_cast<int>(phi0_.size()), returns_);
  psi_.clear();
  returns_.clear();
  if (!grad.ok()) return grad.status();
  double norm = 0.0;
  for (double g : *grad) norm += g * g;
  norm = std::sqrt(norm);
  f.gradient_norm = norm;
  if (norm > 0.0 && config_.enac_normalise) {
    for (double& g : *grad) g /= norm;
  }
  std::vector<double>& w = policy_.mutable_weights();
  for (size_t i = 0; i < w.size(); ++i) w[i] += config_.enac_alpha * (*grad)[i];
  ++enac_updates_;
  f.enac_updated = true;
  return f;
}

int QpamdpAgent::GreedyAction(const float* observation) const {
  std::vector<double> phi(basis_.size());
  basis_.Compute(observation, phi.data());
  return sarsa_->Greedy(phi.data());
}

void QpamdpAgent::GreedyParameters(const float* observation, int action, float* params) const {
  std::fill(params, params + shape_.parameter_size(), 0.0f);
  std::vector<double> mean(policy_.count(action));
  policy_.Mean(action, observation, mean.data());
  int flat = 0;
  for (int a = 0; a < action; ++a) flat += shape_.param_counts[a];
  for (size_t d = 0; d < mean.size(); ++d) params[flat + d] = static_cast<float>(mean[d]);
}

}  // namespace mpdqn::qpamdp
