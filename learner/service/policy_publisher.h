// PolicyPublisher: the learner's published policies. Each version is checked (every weight
// finite) and converted to the wire once, into an immutable v1::PolicyUpdate that every
// WatchPolicy stream sends as it is (the architecture goes once per stream, beside the first).
// Thread-safe; torch-free.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "common/nets/network_config.h"
#include "mpdqn/v1/learner_service.pb.h"

namespace mpdqn::learner {

// An immutable published policy: its version, and its weights with the episode count and ε of
// its time, as the wire carries them.
struct PolicySnapshot {
  uint64_t version = 0;
  v1::PolicyUpdate update;
};

class PolicyPublisher {
 public:
  // Publishes `tensors` as `version`. FailedPrecondition naming the tensor, and nothing
  // published, when one holds a non-finite value (the actors keep the last finite version).
  absl::Status Publish(uint64_t version, const std::vector<nets::NamedTensor>& tensors,
                       uint64_t global_episodes, double epsilon);
  // The newest snapshot, after waiting up to `max_wait` for one newer than `known_version`;
  // null before the first Publish.
  std::shared_ptr<const PolicySnapshot> Wait(uint64_t known_version,
                                             absl::Duration max_wait) const;
  uint64_t version() const;                       // the newest (0 before the first)
  uint64_t published() const { return published_.load(); }  // versions published so far

 private:
  mutable absl::Mutex mu_;
  std::shared_ptr<const PolicySnapshot> newest_ ABSL_GUARDED_BY(mu_);
  std::atomic<uint64_t> published_{0};
};

}  // namespace mpdqn::learner
