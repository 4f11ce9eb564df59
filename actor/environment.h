// BatchedEnvironment: N environments stepped together through the EnvService message types,
// whether they live in an env server (RemoteEnvironment, over gRPC) or in this process
// (LocalEnvironment, actor/local_environment.h: its own library, so that mpdqn-actor links no
// domain code).
#pragma once

#include <map>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "mpdqn/v1/env_service.pb.h"

namespace mpdqn::actor {

class BatchedEnvironment {
 public:
  virtual ~BatchedEnvironment() = default;
  // The spec and first observations, as the session's open response gave them.
  virtual const v1::OpenSessionResponse& opened() const = 0;
  virtual absl::Status Step(const v1::StepRequest& request, v1::StepResponse* response) = 0;

  const v1::DomainSpec& spec() const { return opened().spec(); }
  int num_envs() const {
    return opened().observations_size() / opened().spec().observation_size();
  }
};

// The open request for `num_envs` environments of a domain with its options, seeded `seed`
// (environment i gets seed + i).
v1::OpenSessionRequest OpenRequestFor(const std::string& domain,
                                      const std::map<std::string, std::string>& options,
                                      int num_envs, uint64_t seed);

}  // namespace mpdqn::actor
