// EpisodeSink: the actor's episode stream to the learner (LearnerService.SubmitEpisodes).
//
// Pipelined: up to `window` requests are written without waiting for their acknowledgements (a
// reader thread collects them), so the actor keeps stepping while the learner inserts. Every
// request carries (stream id, sequence); unacknowledged requests are kept and written again, in
// order and with their sequence numbers, after the stream breaks — or after `ack_timeout`
// without any acknowledgement while requests are outstanding (a learner that stopped
// answering) — and the learner drops any it already accepted, so every episode is stored
// exactly once. The window carries the learner's back-pressure: when it is full, Send waits.
// A learner's DeadlineExceeded answer (its own back-pressure timeout) or Unavailable (shutting
// down, or its episode journal not writable) is retried: the learner stores nothing written
// after such a request on that stream, so the sink reconnects (with backoff) and writes it and
// every later one again, in order — requests keep their order, and so do the pieces of a
// partial episode. Any other refusal is counted as rejected and logged.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "actor/backoff.h"
#include "actor/learner_stub.h"
#include "common/grpc/grpc_util.h"
#include "mpdqn/v1/learner_service.grpc.pb.h"

namespace mpdqn::actor {

struct EpisodeSinkConfig {
  ChannelConfig channel;  // the token and the deadline-free stream context
  LearnerStubFactory stubs;  // empty: ChannelStubFactory(channel)
  std::string actor_id;
  bool evaluation = false;
  size_t window = 4;          // requests in flight (at least 1)
  uint64_t stream_id = 0;     // 0 = a random non-zero id
  // Reconnect (and resend) when outstanding requests get no acknowledgement for this long. The
  // learner answers within its own back-pressure wait (30 s), so the default is safe.
  absl::Duration ack_timeout = absl::Seconds(90);
  BackoffConfig backoff;
  // If set: one line per request the learner acknowledged as accepted, appended (and written
  // to the kernel) as the acknowledgement arrives — "<actor_id> <stream_id> <sequence>
  // <episodes> <steps>" — an audit trail that survives the actor being killed (the chaos test
  // checks the learner stored each of these exactly once).
  std::string ack_log;
};

class EpisodeSink {
 public:
  // `stop` (may be null) ends waits in Send; Flush keeps going until its deadline.
  EpisodeSink(EpisodeSinkConfig config, const std::atomic<bool>* stop);
  ~EpisodeSink();
  EpisodeSink(const EpisodeSink&) = delete;
  EpisodeSink& operator=(const EpisodeSink&) = delete;

  // Adds one finished episode, or one piece of an episode, of `steps` steps to the request
  // being built.
  void Add(const v1::EpisodeData& episode, int64_t steps);
  // Tells the learner, with the request being built, that the partial episode `episode_key`
  // gets no further piece.
  void Abandon(uint64_t episode_key);
  // Queues the request built so far (if it holds anything) and writes it, waiting while
  // `window` requests are unacknowledged. Returns false only when stopping.
  bool Send();
  // Waits until every queued request is acknowledged (also after a stop signal); false at
  // `deadline`.
  bool Flush(absl::Time deadline);

  uint64_t stream_id() const { return stream_id_; }
  // Episodes written (or queued) but not acknowledged.
  size_t unacknowledged();
  // Requests written (or queued) but not acknowledged.
  size_t pending_requests();
  uint64_t rejected();
  // Requests the learner asked to be written again (back-pressure, a journal not writable).
  uint64_t retried();
  // Episodes and steps the learner accepted.
  std::pair<int64_t, int64_t> accepted();
  // Streams opened so far (1 + reconnects).
  int64_t streams_opened();

 private:
  struct Pending {
    v1::SubmitEpisodesRequest request;
    int64_t steps = 0;
    int64_t episodes = 0;  // that the request completes (whole, or last pieces)
  };
  using Stream =
      grpc::ClientReaderWriterInterface<v1::SubmitEpisodesRequest, v1::SubmitEpisodesResponse>;

  bool Drain(size_t max_pending, absl::Time deadline, bool stop_on_signal);
  bool WriteQueued();
  void ReadAcks(Stream* stream);
  bool Connect();
  void Reset();
  bool stopping() const { return stop_ && stop_->load(); }

  const EpisodeSinkConfig config_;
  const std::atomic<bool>* stop_;
  const size_t window_;
  const uint64_t stream_id_;
  Backoff backoff_;
  std::unique_ptr<v1::LearnerService::StubInterface> stub_;
  std::unique_ptr<grpc::ClientContext> context_;
  std::unique_ptr<Stream> stream_;
  std::thread reader_;
  Pending batch_;  // the request being built (the caller's thread only)
  int64_t streams_opened_ = 0;
  int ack_log_fd_ = -1;

  absl::Mutex mu_;
  uint64_t sequence_ ABSL_GUARDED_BY(mu_) = 0;
  std::deque<Pending> pending_ ABSL_GUARDED_BY(mu_);
  size_t written_ ABSL_GUARDED_BY(mu_) = 0;  // of pending_, how many this stream carried
  bool broken_ ABSL_GUARDED_BY(mu_) = false;
  absl::Time last_progress_ ABSL_GUARDED_BY(mu_);  // last acknowledgement or (re)connect
  uint64_t rejected_ ABSL_GUARDED_BY(mu_) = 0;
  uint64_t retried_ ABSL_GUARDED_BY(mu_) = 0;
  int64_t accepted_episodes_ ABSL_GUARDED_BY(mu_) = 0;
  int64_t accepted_steps_ ABSL_GUARDED_BY(mu_) = 0;
};

}  // namespace mpdqn::actor
