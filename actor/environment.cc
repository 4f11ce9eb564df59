#include "actor/environment.h"

#include "common/status.h"

namespace mpdqn::actor {
namespace {

absl::Status ErrorOf(const v1::SessionResponse& r) {
  if (!r.has_error() || r.error().code() == 0) return absl::OkStatus();
  return absl::Status(static_cast<absl::StatusCode>(r.error().code()), r.error().message());
}

}  // namespace

LocalEnvironment::LocalEnvironment()
    : session_(EnvSessionLimits{1 << 20}, &stats_, /*session_id=*/0) {}

absl::StatusOr<std::unique_ptr<LocalEnvironment>> LocalEnvironment::Open(
    const v1::OpenSessionRequest& open) {
  std::unique_ptr<LocalEnvironment> env(new LocalEnvironment());
  v1::SessionRequest request;
  *request.mutable_open() = open;
  v1::SessionResponse response;
  env->session_.Handle(request, &response);
  RETURN_IF_ERROR(ErrorOf(response));
  env->opened_.Swap(response.mutable_open());
  return env;
}

absl::Status LocalEnvironment::Step(const v1::StepRequest& request, v1::StepResponse* response) {
  *request_.mutable_step() = request;
  response_.Clear();
  session_.Handle(request_, &response_);
  RETURN_IF_ERROR(ErrorOf(response_));
  response->Swap(response_.mutable_step());
  return absl::OkStatus();
}

}  // namespace mpdqn::actor
