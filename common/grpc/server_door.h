// The door of every server: one gRPC server interceptor that sees each call before any handler
// runs. With a token configured it cancels every call without it — reflection and any service
// other than mpdqn.v1 included — before the handler reads a message; the mpdqn.v1 handlers
// check the token again with CheckAuth, which answers UNAUTHENTICATED (gRPC 1.51's server
// interceptors can cancel a call but not choose its status, so reflection without the token
// fails with CANCELLED). grpc.health.v1 stays open, so that probes need no secret: it says
// only whether the server is serving. It also caps the calls one peer (one IP address, any
// number of connections) may have open at once; beyond it a call is cancelled, counted and
// logged at most once a second.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "grpcpp/support/server_interceptor.h"

namespace mpdqn {

struct DoorConfig {
  std::string auth_token;  // empty: no token needed
  int max_calls_per_peer = 0;  // 0 = no cap
};

// What the door refused so far (for tests and status).
struct DoorCounts {
  uint64_t unauthenticated = 0;  // calls cancelled for want of the token
  uint64_t over_peer_cap = 0;    // calls cancelled over max_calls_per_peer
};

class ServerDoor : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit ServerDoor(DoorConfig config) : config_(std::move(config)) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override;

  DoorCounts counts() const;
  const std::string& token() const { return config_.auth_token; }
  // The peer's address without its port ("ipv4:127.0.0.1:5555" -> "ipv4:127.0.0.1").
  static std::string PeerHost(const std::string& peer);
  // The methods open without the token.
  static bool IsOpenMethod(const std::string& method);

  // For the interceptors: true if the call may go on (it is counted against its peer then).
  bool Enter(const std::string& method, const std::string& peer, bool authenticated);
  void Leave(const std::string& peer);

 private:
  void LogRefusal(const char* why, const std::string& method, const std::string& peer)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const DoorConfig config_;
  mutable absl::Mutex mu_;
  std::map<std::string, int> open_calls_ ABSL_GUARDED_BY(mu_);
  DoorCounts counts_ ABSL_GUARDED_BY(mu_);
  absl::Time last_log_ ABSL_GUARDED_BY(mu_) = absl::InfinitePast();
};

}  // namespace mpdqn
