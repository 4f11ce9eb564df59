#include "common/nets/network_config.h"

#include <numeric>

#include "absl/strings/str_cat.h"

namespace mpdqn::nets {

absl::StatusOr<Algorithm> ParseAlgorithm(const std::string& name) {
  if (name == "pdqn") return Algorithm::kPdqn;
  if (name == "mpdqn") return Algorithm::kMpdqn;
  if (name == "spdqn") return Algorithm::kSpdqn;
  if (name == "paddpg") return Algorithm::kPaddpg;
  return absl::InvalidArgumentError(
      absl::StrCat("unknown algorithm '", name, "' (pdqn, mpdqn, spdqn, paddpg)"));
}

const char* AlgorithmName(Algorithm a) {
  switch (a) {
    case Algorithm::kPdqn: return "pdqn";
    case Algorithm::kMpdqn: return "mpdqn";
    case Algorithm::kSpdqn: return "spdqn";
    case Algorithm::kPaddpg: return "paddpg";
  }
  return "?";
}

absl::StatusOr<Activation> ParseActivation(const std::string& name) {
  if (name == "relu") return Activation::kReLU;
  if (name == "leaky_relu") return Activation::kLeakyReLU;
  return absl::InvalidArgumentError(
      absl::StrCat("unknown activation '", name, "' (relu, leaky_relu)"));
}

const char* ActivationName(Activation a) {
  return a == Activation::kReLU ? "relu" : "leaky_relu";
}

QHead HeadOf(Algorithm a) {
  switch (a) {
    case Algorithm::kPdqn: return QHead::kSinglePass;
    case Algorithm::kSpdqn: return QHead::kSplit;
    default: return QHead::kMultiPass;
  }
}

int64_t NetworkConfig::param_size() const {
  return std::accumulate(param_sizes.begin(), param_sizes.end(), int64_t{0});
}

absl::Status NetworkConfig::Validate() const {
  if (state_size <= 0) return absl::InvalidArgumentError("state_size must be positive");
  // Caps far above every domain's (HFO: 59 features, 3 actions, layers of 1024), so that a
  // description from another process cannot make us allocate without bound.
  if (state_size > kMaxStateSize) {
    return absl::InvalidArgumentError(absl::StrCat("state_size above ", kMaxStateSize));
  }
  if (param_sizes.size() < 2 || param_sizes.size() > kMaxActions) {
    return absl::InvalidArgumentError(absl::StrCat("need 2 to ", kMaxActions, " actions"));
  }
  for (int64_t p : param_sizes) {
    if (p < 0 || p > kMaxParameterBlock) {
      return absl::InvalidArgumentError(
          absl::StrCat("parameter block sizes must lie in [0, ", kMaxParameterBlock, "]"));
    }
  }
  for (const auto* layers : {&q_hidden, &actor_hidden}) {
    if (layers->size() > kMaxHiddenLayers) {
      return absl::InvalidArgumentError(absl::StrCat("at most ", kMaxHiddenLayers, " hidden layers"));
    }
    for (int64_t h : *layers) {
      if (h <= 0 || h > kMaxHiddenWidth) {
        return absl::InvalidArgumentError(
            absl::StrCat("hidden layer sizes must lie in [1, ", kMaxHiddenWidth, "]"));
      }
    }
  }
  if (algorithm == Algorithm::kPaddpg && actor_hidden.empty()) {
    return absl::InvalidArgumentError("PA-DDPG needs at least one actor hidden layer");
  }
  const size_t pw = static_cast<size_t>(param_size() * state_size);
  if (!passthrough_weight.empty() && passthrough_weight.size() != pw) {
    return absl::InvalidArgumentError(absl::StrCat("passthrough_weight needs ", pw, " values, got ",
                                                   passthrough_weight.size()));
  }
  if (!passthrough_bias.empty() &&
      passthrough_bias.size() != static_cast<size_t>(param_size())) {
    return absl::InvalidArgumentError(absl::StrCat("passthrough_bias needs ", param_size(),
                                                   " values, got ", passthrough_bias.size()));
  }
  return absl::OkStatus();
}

std::vector<int> ParamSizesOf(const v1::DomainSpec& spec) {
  std::vector<int> sizes;
  sizes.reserve(static_cast<size_t>(spec.actions_size()));
  for (const v1::ActionSpec& a : spec.actions()) sizes.push_back(a.parameters_size());
  return sizes;
}

std::vector<int> ParamOffsetsOf(const v1::DomainSpec& spec) {
  std::vector<int> offsets = {0};
  for (int p : ParamSizesOf(spec)) offsets.push_back(offsets.back() + p);
  return offsets;
}

}  // namespace mpdqn::nets
