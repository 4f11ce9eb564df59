#include "actor/policy_watcher.h"

#include <cmath>
#include <random>

#include "common/status.h"
#include "common/wire/policy_wire.h"
#include "spdlog/spdlog.h"

namespace mpdqn::actor {

PolicyWatcher::PolicyWatcher(PolicyWatcherConfig config, const std::atomic<bool>* stop)
    : config_(std::move(config)), stop_(stop) {
  thread_ = std::thread(&PolicyWatcher::Run, this);
}

PolicyWatcher::~PolicyWatcher() { Stop(); }

void PolicyWatcher::Stop() {
  stopping_ = true;
  {
    absl::MutexLock lock(&mu_);
    if (context_) context_->TryCancel();
  }
  if (thread_.joinable()) thread_.join();
}

void PolicyWatcher::Run() {
  Backoff backoff(std::random_device{}(), &stopping_, config_.backoff);
  while (!stopping()) {
    auto made = config_.stubs ? config_.stubs() : ChannelStubFactory(config_.channel)();
    if (!made.ok()) {
      spdlog::error("policy stream: {}", made.status().ToString());
      return;
    }
    std::unique_ptr<v1::LearnerService::StubInterface> stub = std::move(*made);
    grpc::ClientContext context;
    PrepareContext(&context, config_.channel, absl::InfiniteDuration());
    v1::WatchPolicyRequest request;
    request.set_actor_id(config_.actor_id);
    {
      absl::MutexLock lock(&mu_);
      if (stopping()) break;
      context_ = &context;
      ++streams_opened_;
    }
    auto reader = stub->WatchPolicy(&context, request);
    v1::PolicyUpdate update;
    // The architecture comes once, with a stream's first weights; later versions are weights.
    bool stream_architecture = false;
    while (!stopping() && reader->Read(&update)) {
      backoff.Reset();
      absl::Status refused;
      std::shared_ptr<const std::vector<nets::NamedTensor>> tensors;
      if (update.has_architecture()) {
        refused = ArchitectureFromProto(update.architecture()).status();
        stream_architecture = refused.ok();
      }
      if (refused.ok() && update.tensors_size() > 0) {
        auto parsed = TensorsFromProto(update.tensors());
        if (!parsed.ok()) {
          refused = parsed.status();
        } else if (!stream_architecture) {
          refused = absl::InvalidArgumentError("weights before the network architecture");
        } else {
          tensors = std::make_shared<const std::vector<nets::NamedTensor>>(std::move(*parsed));
        }
      }
      absl::MutexLock lock(&mu_);
      if (!refused.ok()) {
        if (refused_++ == 0 || refused_ % 100 == 0) {
          spdlog::error("policy version {} refused ({} so far): {}", update.version(), refused_,
                        refused.ToString());
        }
        continue;
      }
      if (std::isfinite(update.epsilon()) && update.epsilon() >= 0.0 && update.epsilon() <= 1.0) {
        epsilon_ = update.epsilon();
      }
      if (update.has_architecture()) architecture_ = update.architecture();
      if (tensors) {
        version_ = update.version();
        tensors_ = std::move(tensors);
        has_weights_ = true;
      }
    }
    if (stopping()) context.TryCancel();
    grpc::Status s = reader->Finish();
    {
      absl::MutexLock lock(&mu_);
      context_ = nullptr;
    }
    if (!stopping()) {
      spdlog::warn("policy stream from {} ended ({}); reconnecting", config_.channel.target,
                   s.error_message());
      backoff.Wait();
    }
  }
}

bool PolicyWatcher::WaitForWeights(absl::Duration timeout) {
  absl::MutexLock lock(&mu_);
  mu_.AwaitWithTimeout(absl::Condition(&has_weights_), timeout);
  return has_weights_;
}

v1::NetworkArchitecture PolicyWatcher::architecture() {
  absl::MutexLock lock(&mu_);
  return architecture_;
}

absl::Status PolicyWatcher::ApplyNewest(nets::PolicyNetworks& policy, uint64_t* applied_version,
                                        double* epsilon) {
  std::shared_ptr<const std::vector<nets::NamedTensor>> tensors;
  uint64_t version;
  {
    absl::MutexLock lock(&mu_);
    if (epsilon) *epsilon = epsilon_;
    if (!has_weights_ || version_ == *applied_version) return absl::OkStatus();
    tensors = tensors_;
    version = version_;
  }
  // The applied version follows the weights in use: it moves only when the import succeeded.
  MPDQN_RETURN_IF_ERROR(nets::ImportParameters(*tensors, policy->ActingModules()));
  *applied_version = version;
  return absl::OkStatus();
}

uint64_t PolicyWatcher::version() {
  absl::MutexLock lock(&mu_);
  return version_;
}

double PolicyWatcher::epsilon() {
  absl::MutexLock lock(&mu_);
  return epsilon_;
}

int64_t PolicyWatcher::refused() {
  absl::MutexLock lock(&mu_);
  return refused_;
}

int64_t PolicyWatcher::streams_opened() {
  absl::MutexLock lock(&mu_);
  return streams_opened_;
}

}  // namespace mpdqn::actor
