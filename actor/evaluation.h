// Greedy evaluation, the paper's protocol: ε = 0, no parameter noise, a fixed number of whole
// episodes, spread evenly over the environments (environment i contributes its first m_i
// episodes, Σ m_i = N) so short episodes are not over-counted.
#pragma once

#include "absl/status/statusor.h"
#include "actor/environment.h"
#include "actor/evaluation_tally.h"
#include "actor/policy_actor.h"
#include "common/nets/policy.h"

namespace mpdqn::actor {

absl::StatusOr<EvaluationResult> EvaluateGreedy(nets::PolicyNetworks policy,
                                                BatchedEnvironment* env, int episodes);

}  // namespace mpdqn::actor
