// LearnerApi: what the gRPC edge (LearnerServiceImpl) asks of the learner, torch-free, so the
// edge compiles without LibTorch and can be driven by a fake in tests. Learner implements it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "common/nets/network_config.h"
#include "learner/service/learner_stats.h"
#include "learner/service/policy_publisher.h"
#include "mpdqn/v1/learner_service.pb.h"

namespace mpdqn::learner {

// The id a request is counted, de-duplicated and journalled under: its actor_id, or for a
// client that sends none one stable name per stream ("anonymous-<stream id, hex>", the same
// across its reconnects), and "anonymous" for all such clients without a stream id — never a
// name that changes with every connection.
std::string ActorIdOf(const v1::SubmitEpisodesRequest& request);

class LearnerApi {
 public:
  virtual ~LearnerApi() = default;
  // See Learner for each.
  virtual absl::Status Submit(const std::string& actor_id,
                              const v1::SubmitEpisodesRequest& request,
                              absl::Duration max_wait) = 0;
  virtual std::shared_ptr<const PolicySnapshot> WaitForPolicy(uint64_t known_version,
                                                              absl::Duration max_wait) = 0;
  virtual const nets::NetworkConfig& networks() const = 0;
  virtual uint64_t global_episodes() const = 0;
  virtual double epsilon() const = 0;
  virtual int64_t updates() const = 0;
  virtual void FillStatus(v1::LearnerStatusResponse* out) const = 0;
  virtual LearnerStats& stats() = 0;
  virtual absl::StatusOr<std::string> WriteCheckpoint() = 0;
};

}  // namespace mpdqn::learner
