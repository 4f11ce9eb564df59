// Reading a NetworkConfig from config-file options, and the run scripts' passthrough-layer
// initialisations (platform.md §9, goal.md §11).
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "common/nets/policy.h"
#include "common/options.h"

namespace mpdqn::nets {

// Keys: algorithm, q_hidden, actor_hidden ("256,128,64"), q_activation, actor_activation
// (relu | leaky_relu), q_output_std, actor_output_std (< 0: PyTorch default init),
// passthrough_init (zero | platform | goal). Sizes come from the domain.
absl::StatusOr<NetworkConfig> NetworkConfigFrom(OptionReader& options, int64_t state_size,
                                                std::vector<int64_t> param_sizes);

// Fills config->passthrough_weight/bias for "zero", "platform" or "goal".
absl::Status SetPassthroughInit(const std::string& name, NetworkConfig* config);

}  // namespace mpdqn::nets
