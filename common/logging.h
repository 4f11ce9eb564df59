// Process set-up that every binary does first: spdlog to stderr with one format, and
// abseil's mutex deadlock detection off (Debian's abseil is built without NDEBUG, so it would
// update a lock graph on contended locks: ~2 % of a busy cluster's CPU in the profile).
#pragma once

#include <string>

#include "absl/status/status.h"

namespace mpdqn {

// Sets the global spdlog level ("trace".."off") and pattern, and the mutex mode above.
// Unknown level → InvalidArgument.
absl::Status InitLogging(const std::string& level);

}  // namespace mpdqn
