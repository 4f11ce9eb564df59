// LearnerServiceImpl: the gRPC edge of the Learner (synchronous API: one thread per stream, so
// acknowledgements can wait for the rate limiter). Handlers check the token, validate and
// delegate; statuses are converted only here. Torch-free: it sees the learner through
// LearnerApi.
#pragma once

#include <atomic>
#include <string>

#include "absl/synchronization/mutex.h"
#include "learner/service/learner_api.h"
#include "mpdqn/v1/learner_service.grpc.pb.h"

namespace mpdqn::learner {

class LearnerServiceImpl final : public v1::LearnerService::Service {
 public:
  LearnerServiceImpl(LearnerApi* learner, std::string auth_token)
      : learner_(learner), auth_token_(std::move(auth_token)) {}

  // Makes open WatchPolicy streams return (call before Server::Shutdown).
  void BeginShutdown() { shutting_down_ = true; }

  grpc::Status SubmitEpisodes(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<v1::SubmitEpisodesResponse, v1::SubmitEpisodesRequest>* stream)
      override;
  grpc::Status WatchPolicy(grpc::ServerContext* context, const v1::WatchPolicyRequest* request,
                           grpc::ServerWriter<v1::PolicyUpdate>* writer) override;
  grpc::Status GetStatus(grpc::ServerContext* context, const v1::LearnerStatusRequest* request,
                         v1::LearnerStatusResponse* response) override;
  grpc::Status Checkpoint(grpc::ServerContext* context, const v1::CheckpointRequest* request,
                          v1::CheckpointResponse* response) override;

 private:
  grpc::Status Authenticate(const grpc::ServerContext& context);

  LearnerApi* learner_;
  const std::string auth_token_;
  std::atomic<bool> shutting_down_{false};
  // Checkpoint calls write at most one checkpoint a second (each copies the weights under the
  // update lock and writes a file; a client calling in a loop must not slow training).
  static constexpr absl::Duration kCheckpointInterval = absl::Seconds(1);
  absl::Mutex checkpoint_mu_;
  absl::Time last_checkpoint_ ABSL_GUARDED_BY(checkpoint_mu_) = absl::InfinitePast();
  v1::CheckpointResponse last_checkpoint_response_ ABSL_GUARDED_BY(checkpoint_mu_);
};

}  // namespace mpdqn::learner
