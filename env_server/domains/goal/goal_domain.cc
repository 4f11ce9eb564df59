#include "env_server/domains/goal/goal_domain.h"

namespace mpdqn::domains::goal {

absl::StatusOr<std::unique_ptr<Domain>> CreateGoalDomain(const OptionMap& options) {
  return absl::UnimplementedError("goal-v1 is not implemented yet");
}

}  // namespace mpdqn::domains::goal
