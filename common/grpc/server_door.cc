#include "common/grpc/server_door.h"

#include "absl/strings/match.h"
#include "common/grpc/grpc_util.h"
#include "spdlog/spdlog.h"

namespace mpdqn {
namespace {

using grpc::experimental::InterceptionHookPoints;

class DoorInterceptor : public grpc::experimental::Interceptor {
 public:
  DoorInterceptor(ServerDoor* door, grpc::experimental::ServerRpcInfo* info)
      : door_(door), info_(info) {}
  ~DoorInterceptor() override {
    if (entered_) door_->Leave(peer_);
  }

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            InterceptionHookPoints::POST_RECV_INITIAL_METADATA)) {
      grpc::ServerContextBase* context = info_->server_context();
      peer_ = ServerDoor::PeerHost(context->peer());
      const bool authenticated = CheckAuth(*context, door_->token()).ok();
      entered_ = door_->Enter(info_->method(), peer_, authenticated);
      if (!entered_) context->TryCancel();
    }
    methods->Proceed();
  }

 private:
  ServerDoor* const door_;
  grpc::experimental::ServerRpcInfo* const info_;
  std::string peer_;
  bool entered_ = false;
};

}  // namespace

grpc::experimental::Interceptor* ServerDoor::CreateServerInterceptor(
    grpc::experimental::ServerRpcInfo* info) {
  return new DoorInterceptor(this, info);
}

std::string ServerDoor::PeerHost(const std::string& peer) {
  // ipv4:1.2.3.4:port, ipv6:[::1]:port; unix: peers have no port.
  if (absl::StartsWith(peer, "unix")) return peer;
  const size_t colon = peer.rfind(':');
  const size_t first = peer.find(':');
  return colon != std::string::npos && colon != first ? peer.substr(0, colon) : peer;
}

bool ServerDoor::IsOpenMethod(const std::string& method) {
  return absl::StartsWith(method, "/grpc.health.v1.Health/");
}

bool ServerDoor::Enter(const std::string& method, const std::string& peer, bool authenticated) {
  absl::MutexLock lock(&mu_);
  // The mpdqn.v1 handlers answer a missing token themselves, with UNAUTHENTICATED.
  const bool own = absl::StartsWith(method, "/mpdqn.v1.");
  if (!authenticated && !config_.auth_token.empty() && !own && !IsOpenMethod(method)) {
    ++counts_.unauthenticated;
    LogRefusal("no valid token", method, peer);
    return false;
  }
  int& open = open_calls_[peer];
  if (config_.max_calls_per_peer > 0 && open >= config_.max_calls_per_peer) {
    ++counts_.over_peer_cap;
    LogRefusal("too many open calls from this peer", method, peer);
    if (open == 0) open_calls_.erase(peer);
    return false;
  }
  ++open;
  return true;
}

void ServerDoor::Leave(const std::string& peer) {
  absl::MutexLock lock(&mu_);
  auto it = open_calls_.find(peer);
  if (it != open_calls_.end() && --it->second <= 0) open_calls_.erase(it);
}

DoorCounts ServerDoor::counts() const {
  absl::MutexLock lock(&mu_);
  return counts_;
}

void ServerDoor::LogRefusal(const char* why, const std::string& method, const std::string& peer) {
  const absl::Time now = absl::Now();
  if (now - last_log_ < absl::Seconds(1)) return;
  last_log_ = now;
  spdlog::warn("refused {} from {}: {} ({} without a token, {} over the per-peer cap so far)",
               method, peer, why, counts_.unauthenticated, counts_.over_peer_cap);
}

}  // namespace mpdqn
