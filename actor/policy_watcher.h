// PolicyWatcher: follows the learner's weight push (LearnerService.WatchPolicy) on its own
// thread and keeps the newest policy: its version, architecture, weights (validated by the wire
// layer) and the learner's ε. When the stream ends it reconnects with backoff and jitter.
// Readers copy the newest weights into their own networks between steps (ApplyNewest).
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "actor/backoff.h"
#include "actor/learner_stub.h"
#include "common/grpc/grpc_util.h"
#include "common/nets/policy.h"
#include "mpdqn/v1/learner_service.grpc.pb.h"

namespace mpdqn::actor {

struct PolicyWatcherConfig {
  ChannelConfig channel;
  std::string actor_id;
  BackoffConfig backoff;
  LearnerStubFactory stubs;  // empty: ChannelStubFactory(channel)
};

class PolicyWatcher {
 public:
  // Starts watching at once. `stop` (may be null) ends the watcher as Stop() does.
  PolicyWatcher(PolicyWatcherConfig config, const std::atomic<bool>* stop);
  ~PolicyWatcher();  // Stop()
  PolicyWatcher(const PolicyWatcher&) = delete;
  PolicyWatcher& operator=(const PolicyWatcher&) = delete;

  // Ends the stream and joins the thread.
  void Stop();
  // Waits up to `timeout` for the first weights; true once there are some.
  bool WaitForWeights(absl::Duration timeout);
  // The architecture of the newest weights (meaningful once WaitForWeights returned true).
  v1::NetworkArchitecture architecture();
  // If the newest weights are not `*applied_version`, copies them into `policy`'s acting
  // networks and sets `*applied_version` (also when they do not fit: the error is returned
  // once per version and the previous weights stay). Returns the learner's newest ε in
  // `*epsilon` when given.
  absl::Status ApplyNewest(nets::PolicyNetworks& policy, uint64_t* applied_version,
                           double* epsilon = nullptr);
  uint64_t version();
  double epsilon();
  // Updates received that were refused (malformed tensors or architecture).
  int64_t refused();
  // Streams opened so far (1 + reconnects).
  int64_t streams_opened();

 private:
  void Run();
  bool stopping() const { return stopping_.load() || (stop_ && stop_->load()); }

  const PolicyWatcherConfig config_;
  const std::atomic<bool>* stop_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;

  absl::Mutex mu_;
  grpc::ClientContext* context_ ABSL_GUARDED_BY(mu_) = nullptr;  // the live stream's
  bool has_weights_ ABSL_GUARDED_BY(mu_) = false;
  uint64_t version_ ABSL_GUARDED_BY(mu_) = 0;
  v1::NetworkArchitecture architecture_ ABSL_GUARDED_BY(mu_);
  std::shared_ptr<const std::vector<nets::NamedTensor>> tensors_ ABSL_GUARDED_BY(mu_);
  double epsilon_ ABSL_GUARDED_BY(mu_) = 1.0;
  int64_t refused_ ABSL_GUARDED_BY(mu_) = 0;
  int64_t streams_opened_ ABSL_GUARDED_BY(mu_) = 0;
};

}  // namespace mpdqn::actor
