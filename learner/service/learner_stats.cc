#include "learner/service/learner_stats.h"

#include "absl/strings/str_cat.h"
#include "spdlog/spdlog.h"

namespace mpdqn::learner {

absl::Status LearnerStats::Admit(const std::string& actor_id) {
  {
    absl::MutexLock lock(&mu_);
    if (actors_.size() < kMaxActors || actors_.count(actor_id) > 0) return absl::OkStatus();
    const absl::Time cutoff = absl::Now() - idle_expiry_;
    for (auto it = actors_.begin(); it != actors_.end();) {
      it = it->second.last_seen < cutoff ? actors_.erase(it) : std::next(it);
    }
    if (actors_.size() < kMaxActors) return absl::OkStatus();
  }
  CountError("too_many_actors");
  return absl::ResourceExhaustedError(
      absl::StrCat("the learner tracks at most ", kMaxActors, " actor ids"));
}

void LearnerStats::CountError(const std::string& kind) {
  absl::MutexLock lock(&mu_);
  const uint64_t n = ++errors_[kind];
  // Rate-limited: at most one line per kind and second, with the running count.
  absl::Time& last = last_error_log_[kind];
  const absl::Time now = absl::Now();
  if (now - last >= absl::Seconds(1)) {
    last = now;
    spdlog::warn("refused request ({}), {} so far", kind, n);
  }
}

bool LearnerStats::ScoreEvaluation(const std::string& actor_id,
                                   const v1::SubmitEpisodesRequest& request,
                                   const std::vector<Episode>& episodes) {
  absl::MutexLock lock(&mu_);
  ActorInfo& a = actors_[actor_id];
  a.last_seen = absl::Now();
  a.evaluation = true;
  // De-duplicated like training requests: a resend after a lost acknowledgement is
  // acknowledged again without being scored twice.
  if (request.stream_id() != 0) {
    if (a.eval_sequence.first == request.stream_id() &&
        request.sequence() <= a.eval_sequence.second) {
      return false;
    }
    a.eval_sequence = {request.stream_id(), request.sequence()};
  }
  for (size_t i = 0; i < episodes.size(); ++i) {
    const v1::EpisodeData& d = request.episodes(static_cast<int>(i));
    a.episodes += 1;
    a.steps += episodes[i].length();
    a.last_version = d.policy_version();
    ++eval_episodes_;
    recent_eval_.Add(episodes[i].undiscounted_return(), d.goal_scored(), episodes[i].length());
  }
  return true;
}

void LearnerStats::CountStored(const std::string& actor_id,
                               const std::vector<StoredEpisode>& stored) {
  int64_t steps = 0, ended = 0;
  for (const StoredEpisode& s : stored) {
    steps += s.steps;
    ended += s.ends;
  }
  episodes_rate_.Add(static_cast<uint64_t>(ended));
  steps_rate_.Add(static_cast<uint64_t>(steps));
  absl::MutexLock lock(&mu_);
  ActorInfo& a = actors_[actor_id];
  a.last_seen = absl::Now();
  a.evaluation = false;
  a.steps += static_cast<uint64_t>(steps);
  for (const StoredEpisode& s : stored) {
    a.last_version = s.policy_version;
    if (!s.ends) continue;
    a.episodes += 1;
    // An episode whose first pieces were not seen (stored before a restart) has no known
    // return: it is counted, not scored.
    if (s.whole) recent_train_.Add(s.episode_return, s.goal, static_cast<int>(s.length));
  }
}

void LearnerStats::Fill(uint64_t policy_version, v1::LearnerStatusResponse* out) const {
  out->set_updates_per_second(updates_rate_.PerSecond());
  out->set_episodes_per_second(episodes_rate_.PerSecond());
  out->set_steps_per_second(steps_rate_.PerSecond());
  absl::MutexLock lock(&mu_);
  const absl::Time now = absl::Now();
  for (const auto& [id, a] : actors_) {
    v1::ActorStatus* s = out->add_actors();
    s->set_actor_id(id);
    s->set_last_seen_s_ago(absl::ToDoubleSeconds(now - a.last_seen));
    s->set_episodes(a.episodes);
    s->set_steps(a.steps);
    s->set_policy_lag(policy_version > a.last_version ? policy_version - a.last_version : 0);
    s->set_evaluation(a.evaluation);
  }
  if (!recent_train_.empty()) {
    out->set_recent_return(recent_train_.mean_return());
    out->set_recent_p_goal(recent_train_.p_goal());
  }
  if (!recent_eval_.empty()) {
    out->set_eval_return(recent_eval_.mean_return());
    out->set_eval_p_goal(recent_eval_.p_goal());
    out->set_eval_steps_to_goal(recent_eval_.steps_to_goal());
  }
  out->set_eval_episodes(eval_episodes_);
  for (const auto& [kind, count] : errors_) {
    v1::ErrorCount* e = out->add_errors();
    e->set_kind(kind);
    e->set_count(count);
  }
}

void WriteLearnerMetrics(const v1::LearnerStatusResponse& s,
                         const LatencyHistogram::Snapshot& submit_latency,
                         metrics::MetricsWriter& w) {
  const metrics::Labels role = {{"algorithm", s.algorithm()}, {"domain", s.domain()}};
  auto counter = [&](const char* name, const char* help, double value) {
    w.Counter(name, help, value, role);
  };
  auto gauge = [&](const char* name, const char* help, double value) {
    w.Gauge(name, help, value, role);
  };
  counter("mpdqn_learner_updates_total", "Agent updates run", static_cast<double>(s.updates()));
  counter("mpdqn_learner_episodes_received_total", "Training episodes stored",
          static_cast<double>(s.episodes_received()));
  counter("mpdqn_learner_steps_received_total", "Training transitions stored",
          static_cast<double>(s.steps_received()));
  counter("mpdqn_learner_eval_episodes_total", "Evaluation episodes scored",
          static_cast<double>(s.eval_episodes()));
  gauge("mpdqn_learner_replay_size", "Transitions in the replay memory",
        static_cast<double>(s.replay_size()));
  gauge("mpdqn_learner_open_episodes", "Partial episodes whose last piece has not arrived",
        static_cast<double>(s.open_episodes()));
  gauge("mpdqn_learner_replay_bytes", "Bytes of the replay memory",
        static_cast<double>(s.replay_bytes()));
  gauge("mpdqn_learner_samples_per_insert", "Minibatch samples drawn per stored transition",
        s.samples_per_insert());
  gauge("mpdqn_learner_policy_version", "Version of the newest published policy",
        static_cast<double>(s.policy_version()));
  gauge("mpdqn_learner_q_loss", "Q-network loss of the last update", s.q_loss());
  gauge("mpdqn_learner_actor_objective", "Parameter-actor objective of the last update",
        s.actor_objective());
  gauge("mpdqn_learner_epsilon", "Exploration rate sent to actors", s.epsilon());
  gauge("mpdqn_learner_recent_return", "Training return, last 100 episodes", s.recent_return());
  gauge("mpdqn_learner_recent_p_goal", "Training P(goal), last 100 episodes", s.recent_p_goal());
  gauge("mpdqn_learner_eval_return", "Greedy evaluation return, last 100 episodes",
        s.eval_return());
  gauge("mpdqn_learner_eval_p_goal", "Greedy evaluation P(goal), last 100 episodes",
        s.eval_p_goal());
  gauge("mpdqn_learner_resident_memory_bytes", "Resident memory of the learner process",
        static_cast<double>(s.resident_memory_bytes()));
  for (const auto& a : s.actors()) {
    w.Gauge("mpdqn_learner_actor_policy_lag",
            "Policy versions between the newest and an actor's last episode",
            static_cast<double>(a.policy_lag()), {{"actor", a.actor_id()}});
  }
  for (const auto& e : s.errors()) {
    w.Counter("mpdqn_learner_refused_requests_total", "Refused requests by kind",
              static_cast<double>(e.count()), {{"kind", e.kind()}});
  }
  w.Histogram("mpdqn_learner_submit_seconds", "Time to answer one SubmitEpisodes request",
              submit_latency);
}

}  // namespace mpdqn::learner
