// Fakes of the learner for unit tests of its clients (EpisodeSink, PolicyWatcher), with no
// server: gMock's generated MockLearnerServiceStub, and scripted streams it can hand out.
//   auto stubs = FakeLearner::Factory(&learner);  // an EpisodeSinkConfig::stubs
// FakeSubmitStream answers each request it is written with `answer(request)`, or breaks (Read
// fails, Finish is UNAVAILABLE) when that returns nullopt; every write is recorded.
// FakePolicyStream hands out a list of PolicyUpdates, then ends. Reads never block for more than
// a second (a sink's reader waits on one while the sink closes), so a test cannot hang.
#pragma once

#include <gmock/gmock.h>

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "actor/learner_stub.h"
#include "mpdqn/v1/learner_service_mock.grpc.pb.h"

namespace mpdqn::testing {

using SubmitAnswer =
    std::function<std::optional<v1::SubmitEpisodesResponse>(const v1::SubmitEpisodesRequest&)>;

class FakeSubmitStream final
    : public grpc::ClientReaderWriterInterface<v1::SubmitEpisodesRequest,
                                               v1::SubmitEpisodesResponse> {
 public:
  FakeSubmitStream(SubmitAnswer answer, std::vector<v1::SubmitEpisodesRequest>* written,
                   absl::Mutex* written_mu)
      : answer_(std::move(answer)), written_(written), written_mu_(written_mu) {}

  bool Write(const v1::SubmitEpisodesRequest& msg, grpc::WriteOptions) override {
    absl::MutexLock lock(&mu_);
    if (broken_) return false;
    {
      absl::MutexLock w(written_mu_);
      written_->push_back(msg);
    }
    queue_.push_back(msg);
    return true;
  }
  bool Read(v1::SubmitEpisodesResponse* out) override {
    absl::MutexLock lock(&mu_);
    auto ready = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
      return broken_ || done_ || !queue_.empty();
    };
    if (!mu_.AwaitWithTimeout(absl::Condition(&ready), absl::Seconds(1)) || queue_.empty()) {
      broken_ = true;
      return false;
    }
    const v1::SubmitEpisodesRequest request = std::move(queue_.front());
    queue_.pop_front();
    std::optional<v1::SubmitEpisodesResponse> answer = answer_(request);
    if (!answer) {
      broken_ = true;
      return false;
    }
    // A learner ends the stream after a retryable refusal (it stores nothing written after it).
    const int code = answer->error().code();
    broken_ = code == static_cast<int>(grpc::StatusCode::DEADLINE_EXCEEDED) ||
              code == static_cast<int>(grpc::StatusCode::UNAVAILABLE);
    *out = std::move(*answer);
    return true;
  }
  bool WritesDone() override {
    absl::MutexLock lock(&mu_);
    done_ = true;
    return true;
  }
  grpc::Status Finish() override {
    absl::MutexLock lock(&mu_);
    return broken_ ? grpc::Status(grpc::StatusCode::UNAVAILABLE, "the fake stream broke")
                   : grpc::Status::OK;
  }
  void WaitForInitialMetadata() override {}
  bool NextMessageSize(uint32_t* sz) override {
    *sz = 1u << 20;
    return true;
  }

 private:
  const SubmitAnswer answer_;
  std::vector<v1::SubmitEpisodesRequest>* const written_;
  absl::Mutex* const written_mu_;
  absl::Mutex mu_;
  std::deque<v1::SubmitEpisodesRequest> queue_ ABSL_GUARDED_BY(mu_);
  bool broken_ ABSL_GUARDED_BY(mu_) = false;
  bool done_ ABSL_GUARDED_BY(mu_) = false;
};

class FakePolicyStream final : public grpc::ClientReaderInterface<v1::PolicyUpdate> {
 public:
  explicit FakePolicyStream(std::vector<v1::PolicyUpdate> updates)
      : updates_(updates.begin(), updates.end()) {}
  bool Read(v1::PolicyUpdate* out) override {
    if (updates_.empty()) {
      absl::SleepFor(absl::Milliseconds(20));  // a stream that ends: the watcher reconnects
      return false;
    }
    *out = std::move(updates_.front());
    updates_.pop_front();
    return true;
  }
  grpc::Status Finish() override { return grpc::Status(grpc::StatusCode::UNAVAILABLE, "ended"); }
  void WaitForInitialMetadata() override {}
  bool NextMessageSize(uint32_t* sz) override {
    *sz = 1u << 20;
    return true;
  }

 private:
  std::deque<v1::PolicyUpdate> updates_;
};

// A learner for a client under test: every stub the factory makes is a gMock stub whose
// SubmitEpisodes streams answer with `answer` (call index = streams opened so far) and whose
// WatchPolicy streams hand out `policy(stream index)`.
struct FakeLearner {
  std::function<SubmitAnswer(int stream)> answer;
  std::function<std::vector<v1::PolicyUpdate>(int stream)> policy;
  absl::Mutex mu;
  std::vector<v1::SubmitEpisodesRequest> written ABSL_GUARDED_BY(mu);
  int submit_streams ABSL_GUARDED_BY(mu) = 0;
  int policy_streams ABSL_GUARDED_BY(mu) = 0;

  std::vector<v1::SubmitEpisodesRequest> Written() {
    absl::MutexLock lock(&mu);
    return written;
  }

  actor::LearnerStubFactory Factory() {
    return [this]() -> absl::StatusOr<std::unique_ptr<v1::LearnerService::StubInterface>> {
      auto stub = std::make_unique<::testing::NiceMock<v1::MockLearnerServiceStub>>();
      ON_CALL(*stub, SubmitEpisodesRaw(::testing::_))
          .WillByDefault([this](grpc::ClientContext*) {
            int n;
            {
              absl::MutexLock lock(&mu);
              n = submit_streams++;
            }
            return new FakeSubmitStream(answer(n), &written, &mu);
          });
      ON_CALL(*stub, WatchPolicyRaw(::testing::_, ::testing::_))
          .WillByDefault([this](grpc::ClientContext*, const v1::WatchPolicyRequest&) {
            int n;
            {
              absl::MutexLock lock(&mu);
              n = policy_streams++;
            }
            return new FakePolicyStream(policy(n));
          });
      return std::unique_ptr<v1::LearnerService::StubInterface>(std::move(stub));
    };
  }
};

// An acknowledgement of `request`: accepted, or refused with `code`.
inline v1::SubmitEpisodesResponse Ack(const v1::SubmitEpisodesRequest& request,
                                      int code = 0) {
  v1::SubmitEpisodesResponse r;
  r.set_sequence(request.sequence());
  r.set_accepted(code == 0);
  if (code != 0) {
    r.mutable_error()->set_code(code);
    r.mutable_error()->set_message("refused by the fake");
  }
  return r;
}

}  // namespace mpdqn::testing
