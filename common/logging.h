// Logging set-up: every binary logs through spdlog to stderr with one format.
#pragma once

#include <string>

#include "absl/status/status.h"

namespace mpdqn {

// Sets the global spdlog level ("trace".."off") and pattern. Unknown level → InvalidArgument.
absl::Status InitLogging(const std::string& level);

}  // namespace mpdqn
