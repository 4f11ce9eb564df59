// GoalDomain: Robot Soccer Goal behind the Domain interface (work in progress).
#pragma once

#include <memory>

#include "absl/status/statusor.h"
#include "env_server/domains/domain.h"

namespace mpdqn::domains::goal {

absl::StatusOr<std::unique_ptr<Domain>> CreateGoalDomain(const OptionMap& options);

}  // namespace mpdqn::domains::goal
