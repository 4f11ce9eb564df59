#include "learner/service/policy_publisher.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/wire/policy_wire.h"

namespace mpdqn::learner {

absl::Status PolicyPublisher::Publish(uint64_t version,
                                      const std::vector<nets::NamedTensor>& tensors,
                                      uint64_t global_episodes, double epsilon) {
  for (const nets::NamedTensor& t : tensors) {
    if (!std::all_of(t.data.begin(), t.data.end(), [](float v) { return std::isfinite(v); })) {
      return absl::FailedPreconditionError(absl::StrCat(
          "version ", version, ": tensor '", t.name, "' holds a non-finite value: not published"));
    }
  }
  auto snapshot = std::make_shared<PolicySnapshot>();
  snapshot->version = version;
  snapshot->update.set_version(version);
  snapshot->update.set_global_episodes(global_episodes);
  snapshot->update.set_epsilon(epsilon);
  TensorsToProto(tensors, snapshot->update.mutable_tensors());
  ++published_;
  absl::MutexLock lock(&mu_);
  newest_ = std::move(snapshot);
  return absl::OkStatus();
}

std::shared_ptr<const PolicySnapshot> PolicyPublisher::Wait(uint64_t known_version,
                                                            absl::Duration max_wait) const {
  absl::MutexLock lock(&mu_);
  auto newer = [&]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    return newest_ != nullptr && newest_->version > known_version;
  };
  mu_.AwaitWithTimeout(absl::Condition(&newer), max_wait);
  return newest_;
}

uint64_t PolicyPublisher::version() const {
  absl::MutexLock lock(&mu_);
  return newest_ != nullptr ? newest_->version : 0;
}

}  // namespace mpdqn::learner
