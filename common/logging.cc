#include "common/logging.h"

#include "absl/synchronization/mutex.h"
#include "spdlog/spdlog.h"

namespace mpdqn {

absl::Status InitLogging(const std::string& level) {
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  spdlog::level::level_enum lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") {
    return absl::InvalidArgumentError("unknown log level '" + level +
                                      "' (trace, debug, info, warn, error, critical, off)");
  }
  spdlog::set_level(lvl);
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%^%l%$] %v");
  return absl::OkStatus();
}

}  // namespace mpdqn
