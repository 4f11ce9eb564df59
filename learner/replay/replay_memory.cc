#include "learner/replay/replay_memory.h"

#include <algorithm>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "common/status.h"

namespace mpdqn::learner {

absl::Status ReplayConfig::Validate() const {
  if (capacity < 1) return absl::InvalidArgumentError("replay capacity must be >= 1");
  if (observation_size < 1) return absl::InvalidArgumentError("observation_size must be >= 1");
  if (parameter_size < 0 || score_size < 0 || num_actions < 1 || max_episode_length < 0) {
    return absl::InvalidArgumentError("bad sizes");
  }
  if (!(gamma >= 0.0 && gamma <= 1.0)) return absl::InvalidArgumentError("gamma outside [0, 1]");
  if (!(reward_scale > 0.0)) return absl::InvalidArgumentError("reward_scale must be positive");
  return absl::OkStatus();
}

EpisodeLimits ReplayConfig::limits() const {
  EpisodeLimits l;
  l.observation_size = observation_size;
  l.parameter_size = parameter_size;
  l.score_size = score_size;
  l.num_actions = num_actions;
  l.max_length = max_episode_length;
  return l;
}

Batch Batch::To(const torch::Device& device) const {
  if (device.is_cpu()) return *this;
  Batch b;
  b.states = states.to(device);
  b.actions = actions.to(device);
  b.params = params.to(device);
  if (scores.defined()) b.scores = scores.to(device);
  b.rewards = rewards.to(device);
  b.next_states = next_states.to(device);
  b.terminals = terminals.to(device);
  b.returns = returns.to(device);
  return b;
}

ReplayMemory::ReplayMemory(const ReplayConfig& config)
    : config_(config), checker_(config.limits()) {
  MPDQN_CHECK_OK(config.Validate());
  const size_t n = static_cast<size_t>(config.capacity);
  states_.resize(n * config.observation_size);
  next_states_.resize(n * config.observation_size);
  params_.resize(n * config.parameter_size);
  scores_.resize(n * config.score_size);
  rewards_.resize(n);
  terminals_.resize(n);
  returns_.resize(n);
  actions_.resize(n);
}

int64_t ReplayMemory::bytes() const {
  return static_cast<int64_t>((states_.size() + next_states_.size() + params_.size() +
                               scores_.size() + rewards_.size() + terminals_.size() +
                               returns_.size()) *
                                  sizeof(float) +
                              actions_.size() * sizeof(int64_t));
}

absl::StatusOr<CheckedEpisode> EpisodeChecker::Check(const Episode& e, std::string* kind) const {
  MPDQN_RETURN_IF_ERROR(ValidateEpisode(e, limits_, kind));
  return CheckedEpisode(&e, this);
}

absl::Status ReplayMemory::InsertEpisode(const Episode& e) {
  MPDQN_ASSIGN_OR_RETURN(CheckedEpisode checked, checker_.Check(e));
  Insert(checked);
  return absl::OkStatus();
}

void ReplayMemory::Insert(const CheckedEpisode& checked) {
  MPDQN_CHECK(checked.checker_ == &checker_);  // checked against this replay's limits
  const Episode& e = checked.episode();
  const int64_t t_len = e.length();
  // Monte-Carlo returns of the scaled rewards, backwards in double (as the reference):
  // G_{T-1} = r_{T-1}, G_t = r_t + γ·G_{t+1}; stored as float32.
  std::vector<double> g(t_len);
  const double scale = config_.reward_scale;
  g[t_len - 1] = e.rewards[t_len - 1] * scale;
  for (int64_t t = t_len - 2; t >= 0; --t) g[t] = e.rewards[t] * scale + config_.gamma * g[t + 1];
  if (config_.first_return_zero && t_len >= 2) g[0] = 0.0;
  for (int64_t t = 0; t < t_len; ++t) {
    const bool last = t == t_len - 1;
    Store(e, t, last && (e.terminal || config_.truncation_as_terminal), g[t]);
  }
}

absl::Status ReplayMemory::InsertTransition(const Episode& e, int64_t t, bool ended) {
  MPDQN_RETURN_IF_ERROR(ValidateTransition(e, t, config_.limits()));
  Store(e, t, ended && (e.terminal || config_.truncation_as_terminal), 0.0);
  return absl::OkStatus();
}

void ReplayMemory::InsertSteps(const CheckedEpisode& checked, bool ended) {
  MPDQN_CHECK(checked.checker_ == &checker_);
  const Episode& e = checked.episode();
  const int64_t n = e.length();
  for (int64_t t = 0; t < n; ++t) {
    Store(e, t, ended && t == n - 1 && (e.terminal || config_.truncation_as_terminal), 0.0);
  }
}

void ReplayMemory::Store(const Episode& e, int64_t t, bool terminal, double mc_return) {
  const int s = config_.observation_size, p = config_.parameter_size, k = config_.score_size;
  const int64_t i = next_;
  std::memcpy(&states_[i * s], &e.observations[t * s], s * sizeof(float));
  std::memcpy(&next_states_[i * s], &e.observations[(t + 1) * s], s * sizeof(float));
  if (p) std::memcpy(&params_[i * p], &e.params[t * p], p * sizeof(float));
  if (k) std::memcpy(&scores_[i * k], &e.scores[t * k], k * sizeof(float));
  actions_[i] = e.actions[t];
  rewards_[i] = static_cast<float>(e.rewards[t] * config_.reward_scale);
  if (config_.store_all_nonterminal) terminal = false;
  terminals_[i] = terminal ? 1.0f : 0.0f;
  returns_[i] = static_cast<float>(mc_return);
  next_ = (next_ + 1) % config_.capacity;
  size_ = std::min(size_ + 1, config_.capacity);
  ++inserted_;
}

void ReplayMemory::EnsureBatch(int64_t b, Batch* out) const {
  if (out->size() == b) return;
  const int s = config_.observation_size, p = config_.parameter_size, k = config_.score_size;
  out->states = torch::empty({b, s});
  out->next_states = torch::empty({b, s});
  out->params = torch::empty({b, p});
  out->scores = k ? torch::empty({b, k}) : torch::Tensor();
  out->actions = torch::empty({b}, torch::kInt64);
  out->rewards = torch::empty({b});
  out->terminals = torch::empty({b});
  out->returns = torch::empty({b});
}

void ReplayMemory::Sample(int64_t batch_size, std::mt19937_64& rng, Batch* out) const {
  MPDQN_CHECK(size_ > 0);
  index_scratch_.resize(batch_size);
  std::uniform_int_distribution<int64_t> pick(0, size_ - 1);
  for (int64_t& i : index_scratch_) i = pick(rng);
  Gather(index_scratch_, out);
}

void ReplayMemory::Gather(const std::vector<int64_t>& indices, Batch* out) const {
  const int64_t b = static_cast<int64_t>(indices.size());
  EnsureBatch(b, out);
  const int s = config_.observation_size, p = config_.parameter_size, k = config_.score_size;
  float* st = out->states.data_ptr<float>();
  float* ns = out->next_states.data_ptr<float>();
  float* pa = out->params.data_ptr<float>();
  float* sc = k ? out->scores.data_ptr<float>() : nullptr;
  int64_t* ac = out->actions.data_ptr<int64_t>();
  float* rw = out->rewards.data_ptr<float>();
  float* te = out->terminals.data_ptr<float>();
  float* re = out->returns.data_ptr<float>();
  for (int64_t r = 0; r < b; ++r) {
    const int64_t i = indices[r];
    MPDQN_CHECK(i >= 0 && i < size_);
    std::memcpy(st + r * s, &states_[i * s], s * sizeof(float));
    std::memcpy(ns + r * s, &next_states_[i * s], s * sizeof(float));
    if (p) std::memcpy(pa + r * p, &params_[i * p], p * sizeof(float));
    if (k) std::memcpy(sc + r * k, &scores_[i * k], k * sizeof(float));
    ac[r] = actions_[i];
    rw[r] = rewards_[i];
    te[r] = terminals_[i];
    re[r] = returns_[i];
  }
}

}  // namespace mpdqn::learner
