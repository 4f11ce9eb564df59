// How the actor's learner clients (EpisodeSink, PolicyWatcher) get a LearnerService stub: a
// factory they call for every new stream. By default a channel from their ChannelConfig (token,
// TLS, keepalive); unit tests pass a factory that returns gMock stubs
// (tests/testing/learner_fakes.h), integration tests a real server on a loopback port.
#pragma once

#include <functional>
#include <memory>

#include "absl/status/statusor.h"
#include "common/grpc/grpc_util.h"
#include "mpdqn/v1/learner_service.grpc.pb.h"

namespace mpdqn::actor {

using LearnerStubFactory =
    std::function<absl::StatusOr<std::unique_ptr<v1::LearnerService::StubInterface>>()>;

// A factory that opens a channel as `channel` says (MakeChannel) and a stub on it.
inline LearnerStubFactory ChannelStubFactory(const ChannelConfig& channel) {
  return [channel]() -> absl::StatusOr<std::unique_ptr<v1::LearnerService::StubInterface>> {
    absl::StatusOr<std::shared_ptr<grpc::Channel>> c = MakeChannel(channel);
    if (!c.ok()) return c.status();
    return std::unique_ptr<v1::LearnerService::StubInterface>(v1::LearnerService::NewStub(*c));
  };
}

}  // namespace mpdqn::actor
