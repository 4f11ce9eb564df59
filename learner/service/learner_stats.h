// LearnerStats: what the learner reports of its traffic — the table of actors (bounded; ids
// idle for a while are forgotten when it is full), the training and evaluation windows,
// refusals by kind (each kind logged at most once a second), rates and the submit latency.
// GetStatus and /metrics read the same figures (Learner::FillStatus, WriteLearnerMetrics).
// Thread-safe; no disk I/O.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "common/episode.h"
#include "common/episode_window.h"
#include "common/latency_histogram.h"
#include "common/metrics/metrics_server.h"
#include "common/rate_meter.h"
#include "mpdqn/v1/learner_service.pb.h"

namespace mpdqn::learner {

// What one stored episode or piece adds to the figures.
struct StoredEpisode {
  int64_t steps = 0;
  bool ends = false;   // the episode ended with it
  bool whole = false;  // ... and every piece of it was seen (its return is known)
  bool goal = false;
  int64_t length = 0;
  double episode_return = 0.0;
  uint64_t policy_version = 0;
};

class LearnerStats {
 public:
  static constexpr size_t kMaxActors = 4096;  // distinct actor ids tracked

  explicit LearnerStats(absl::Duration actor_idle_expiry) : idle_expiry_(actor_idle_expiry) {}

  // Whether `actor_id` has a place in the table (with the table full, the ids idle for longer
  // than the expiry are forgotten first); ResourceExhausted, counted, if not.
  absl::Status Admit(const std::string& actor_id);
  // Counts a refused request of `kind`.
  void CountError(const std::string& kind);
  // Scores an evaluation request (`episodes[i]` converted from `request.episodes(i)`). A resend
  // of a (stream id, sequence) already scored is not scored again (false).
  bool ScoreEvaluation(const std::string& actor_id, const v1::SubmitEpisodesRequest& request,
                       const std::vector<Episode>& episodes);
  void CountStored(const std::string& actor_id, const std::vector<StoredEpisode>& stored);
  void CountUpdate() { updates_rate_.Add(1); }
  // The traffic figures of GetStatus: actors (their lag against `policy_version`), windows,
  // refusals, rates.
  void Fill(uint64_t policy_version, v1::LearnerStatusResponse* out) const;

  // Time from a SubmitEpisodes request's arrival to its answer (back-pressure wait included).
  LatencyHistogram submit_latency;

 private:
  struct ActorInfo {
    absl::Time last_seen;
    uint64_t episodes = 0, steps = 0, last_version = 0;
    bool evaluation = false;
    // The last scored evaluation request's (stream id, sequence).
    std::pair<uint64_t, uint64_t> eval_sequence{0, 0};
  };

  const absl::Duration idle_expiry_;
  RateMeter updates_rate_, episodes_rate_, steps_rate_;
  mutable absl::Mutex mu_;
  std::map<std::string, ActorInfo> actors_ ABSL_GUARDED_BY(mu_);
  EpisodeWindow recent_train_ ABSL_GUARDED_BY(mu_);
  EpisodeWindow recent_eval_ ABSL_GUARDED_BY(mu_);
  uint64_t eval_episodes_ ABSL_GUARDED_BY(mu_) = 0;
  std::map<std::string, uint64_t> errors_ ABSL_GUARDED_BY(mu_);
  std::map<std::string, absl::Time> last_error_log_ ABSL_GUARDED_BY(mu_);
};

// The learner's /metrics page: every figure of `status` (a GetStatus answer) and the submit
// latency histogram, under the names docs/cluster.md lists.
void WriteLearnerMetrics(const v1::LearnerStatusResponse& status,
                         const LatencyHistogram::Snapshot& submit_latency,
                         metrics::MetricsWriter& w);

}  // namespace mpdqn::learner
