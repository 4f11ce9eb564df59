// The actor process's runtime without flags: sessions on env servers (round-robin, reconnect
// with backoff), a CPU copy of the learner's policy refreshed between steps (PolicyWatcher),
// exploration as the paper's, and episodes streamed to the learner (EpisodeSink) in pieces as
// they are played, or whole when they end. The episodes in flight in a lost environment session
// are dropped (counted, and the learner told to forget their pieces); nothing acknowledged is
// lost. mpdqn-actor is flag parsing around RunActor.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "actor/backoff.h"
#include "actor/evaluation_tally.h"
#include "common/episode_window.h"
#include "common/exploration_config.h"
#include "common/grpc/grpc_util.h"
#include "common/metrics/metrics_server.h"
#include "common/options.h"
#include "common/rate_meter.h"
#include "mpdqn/v1/actor_service.grpc.pb.h"

namespace mpdqn::actor {

struct ActorConfig {
  std::string domain = "platform";
  OptionMap domain_options;  // sent with OpenSession
  ExplorationConfig exploration;
  ChannelConfig learner;                 // target, token, TLS
  std::vector<ChannelConfig> env_servers;  // tried round-robin
  int num_envs = 8;
  // Environments and exploration of each session are seeded from it (common/seeds.h).
  uint64_t seed = 1;
  std::string actor_id;    // required
  bool evaluation = false;  // greedy, no exploration; episodes only scored by the learner
  int eval_round = 100;     // evaluation: episodes per round, then eval_pause
  absl::Duration eval_pause = absl::Seconds(5);
  int64_t max_episodes = 0;  // 0 = until stopped
  size_t submit_window = 4;  // requests in flight to the learner
  // Training: each episode in progress goes to the learner in pieces of this many transitions
  // as it is played (the last piece when it ends), so a one-step learner samples them at once,
  // as the reference's per-step loop does; 0 (the default) = whole episodes when they end.
  // Evaluation actors send whole episodes.
  int piece_steps = 0;
  absl::Duration ack_timeout = absl::Seconds(90);
  absl::Duration env_connect_timeout = absl::Seconds(2);
  // How long to wait for the learner's acknowledgements at the end (after a stop: stop_flush).
  absl::Duration final_flush = absl::Seconds(120), stop_flush = absl::Seconds(5);
  BackoffConfig backoff;
  std::string ack_log;  // EpisodeSinkConfig::ack_log
  absl::Status Validate() const;
};

// Figures the actor keeps while it runs; ActorStatusService reports them.
class ActorFigures {
 public:
  void Fill(v1::ActorStatusResponse* out);
  absl::Mutex mu;
  v1::ActorStatusResponse status ABSL_GUARDED_BY(mu);
  EpisodeWindow recent ABSL_GUARDED_BY(mu);
  RateMeter steps;
  const absl::Time start = absl::Now();
};

class ActorStatusService final : public v1::ActorService::Service {
 public:
  ActorStatusService(ActorFigures* figures, std::string token)
      : figures_(figures), token_(std::move(token)) {}
  grpc::Status GetStatus(grpc::ServerContext* context, const v1::ActorStatusRequest*,
                         v1::ActorStatusResponse* out) override;

 private:
  ActorFigures* figures_;
  const std::string token_;
};

struct ActorSummary {
  int64_t episodes = 0;           // finished and handed to the sink
  int64_t accepted_episodes = 0;  // acknowledged by the learner
  int64_t accepted_steps = 0;
  size_t unacknowledged = 0;
  int64_t dropped = 0;  // in flight in lost sessions
  uint64_t rejected = 0;
  int64_t sessions = 0;
  // Of the episodes it finished within its quota (those it submitted): return, P(goal)
  // and both steps-to-goal figures, as mpdqn-train's evaluation reports them.
  EvaluationResult figures;
  std::string ToJson(const std::string& actor_id) const;
};

// The actor's /metrics page: the figures of `status` (a GetStatus answer).
void WriteActorMetrics(const v1::ActorStatusResponse& status, metrics::MetricsWriter& w);

// Runs until `stop` or max_episodes, then flushes. Errors only for a bad config or a policy
// whose architecture this actor cannot build; env server and learner failures are retried.
// `figures` (may be null) is kept up to date for a status service.
absl::StatusOr<ActorSummary> RunActor(const ActorConfig& config, const std::atomic<bool>& stop,
                                      ActorFigures* figures = nullptr);

}  // namespace mpdqn::actor
