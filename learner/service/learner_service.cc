#include "learner/service/learner_service.h"

#include "absl/strings/str_cat.h"

#include "common/grpc/grpc_util.h"
#include "common/wire/policy_wire.h"
#include "common/wire/status_wire.h"

namespace mpdqn::learner {

std::string ActorIdOf(const v1::SubmitEpisodesRequest& request) {
  if (!request.actor_id().empty()) return request.actor_id();
  if (request.stream_id() == 0) return "anonymous";
  return absl::StrCat("anonymous-", absl::Hex(request.stream_id()));
}

grpc::Status LearnerServiceImpl::Authenticate(const grpc::ServerContext& context) {
  grpc::Status s = CheckAuth(context, auth_token_);
  if (!s.ok()) learner_->stats().CountError("unauthenticated");
  return s;
}

grpc::Status LearnerServiceImpl::SubmitEpisodes(
    grpc::ServerContext* context,
    grpc::ServerReaderWriter<v1::SubmitEpisodesResponse, v1::SubmitEpisodesRequest>* stream) {
  if (grpc::Status s = Authenticate(*context); !s.ok()) return s;
  v1::SubmitEpisodesRequest request;
  v1::SubmitEpisodesResponse response;
  while (!shutting_down_ && stream->Read(&request)) {
    response.Clear();
    response.set_sequence(request.sequence());
    const std::string actor = ActorIdOf(request);
    const absl::Time start = absl::Now();
    absl::Status s = learner_->Submit(actor, request, absl::Seconds(30));
    learner_->stats().submit_latency.Observe(absl::ToDoubleSeconds(absl::Now() - start));
    response.set_accepted(s.ok());
    if (!s.ok()) StatusToProto(s, response.mutable_error());
    response.set_global_episodes(learner_->global_episodes());
    if (!stream->Write(response)) break;
    if (absl::IsDeadlineExceeded(s) || absl::IsUnavailable(s)) {
      // Nothing written after a request that was not stored is stored on this stream, so an
      // actor that writes the unacknowledged requests again on a new stream keeps their order
      // (the pieces of a partial episode must arrive in order).
      return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                          "request " + std::to_string(request.sequence()) +
                              " was not stored: write it and the later ones again on a new "
                              "stream");
    }
  }
  return grpc::Status::OK;
}

grpc::Status LearnerServiceImpl::WatchPolicy(grpc::ServerContext* context,
                                             const v1::WatchPolicyRequest* request,
                                             grpc::ServerWriter<v1::PolicyUpdate>* writer) {
  if (grpc::Status s = Authenticate(*context); !s.ok()) return s;
  uint64_t sent_version = 0;
  bool first = true;
  v1::PolicyUpdate progress;
  while (!shutting_down_ && !context->IsCancelled()) {
    // A new version, or once a second the episode count alone (ε keeps moving). Versions are
    // the snapshot's own message, converted once for every stream.
    auto snapshot = learner_->WaitForPolicy(first ? 0 : sent_version, absl::Seconds(1));
    bool written;
    if (first) {  // the architecture, once per stream, with the first weights
      v1::PolicyUpdate update = snapshot->update;
      ArchitectureToProto(learner_->networks(), update.mutable_architecture());
      update.set_global_episodes(learner_->global_episodes());
      update.set_epsilon(learner_->epsilon());
      written = writer->Write(update);
    } else if (snapshot->version != sent_version) {
      written = writer->Write(snapshot->update);
    } else {
      progress.set_version(sent_version);
      progress.set_global_episodes(learner_->global_episodes());
      progress.set_epsilon(learner_->epsilon());
      written = writer->Write(progress);
    }
    first = false;
    sent_version = snapshot->version;
    if (!written) break;
  }
  return grpc::Status::OK;
}

grpc::Status LearnerServiceImpl::GetStatus(grpc::ServerContext* context,
                                           const v1::LearnerStatusRequest* request,
                                           v1::LearnerStatusResponse* response) {
  if (grpc::Status s = Authenticate(*context); !s.ok()) return s;
  learner_->FillStatus(response);
  return grpc::Status::OK;
}

grpc::Status LearnerServiceImpl::Checkpoint(grpc::ServerContext* context,
                                            const v1::CheckpointRequest* request,
                                            v1::CheckpointResponse* response) {
  if (grpc::Status s = Authenticate(*context); !s.ok()) return s;
  absl::MutexLock lock(&checkpoint_mu_);
  if (absl::Now() - last_checkpoint_ < kCheckpointInterval) {
    *response = last_checkpoint_response_;
    return grpc::Status::OK;
  }
  auto path = learner_->WriteCheckpoint();
  if (!path.ok()) return ToGrpcStatus(path.status());
  response->set_path(*path);
  response->set_updates(learner_->updates());
  last_checkpoint_ = absl::Now();
  last_checkpoint_response_ = *response;
  return grpc::Status::OK;
}

}  // namespace mpdqn::learner
