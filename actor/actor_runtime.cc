#include "actor/actor_runtime.h"

#include <fstream>
#include <memory>

#include "absl/strings/str_cat.h"
#include "absl/strings/escaping.h"
#include "absl/strings/str_format.h"
#include "actor/collector.h"
#include "actor/episode_pieces.h"
#include "actor/episode_sink.h"
#include "actor/policy_actor.h"
#include "actor/policy_watcher.h"
#include "actor/remote_environment.h"
#include "common/status.h"
#include "common/wire/policy_wire.h"
#include "spdlog/spdlog.h"
#include "common/seeds.h"

namespace mpdqn::actor {

absl::Status ActorConfig::Validate() const {
  if (actor_id.empty()) return absl::InvalidArgumentError("actor_id is empty");
  if (env_servers.empty()) return absl::InvalidArgumentError("no env servers");
  if (learner.target.empty()) return absl::InvalidArgumentError("no learner address");
  if (num_envs < 1 || num_envs > 4096) {
    return absl::InvalidArgumentError(absl::StrCat("num_envs ", num_envs, " outside 1..4096"));
  }
  if (max_episodes < 0) return absl::InvalidArgumentError("max_episodes must be >= 0");
  if (eval_round < 1) return absl::InvalidArgumentError("eval_round must be >= 1");
  if (submit_window < 1) return absl::InvalidArgumentError("submit_window must be >= 1");
  if (piece_steps < 0) return absl::InvalidArgumentError("piece_steps must be >= 0");
  return absl::OkStatus();
}

void ActorFigures::Fill(v1::ActorStatusResponse* out) {
  absl::MutexLock lock(&mu);
  *out = status;
  out->set_uptime_s(absl::ToDoubleSeconds(absl::Now() - start));
  out->set_steps_per_second(steps.PerSecond());
  if (!recent.empty()) {
    out->set_recent_return(recent.mean_return());
    out->set_recent_p_goal(recent.p_goal());
  }
}

grpc::Status ActorStatusService::GetStatus(grpc::ServerContext* context,
                                           const v1::ActorStatusRequest*,
                                           v1::ActorStatusResponse* out) {
  if (grpc::Status s = CheckAuth(*context, token_); !s.ok()) return s;
  figures_->Fill(out);
  return grpc::Status::OK;
}

std::string ActorSummary::ToJson(const std::string& actor_id) const {
  return absl::StrFormat(
      "{\"actor_id\":\"%s\",\"episodes\":%d,\"steps\":%d,\"unacknowledged\":%d,\"dropped\":%d,"
      "\"rejected\":%d,\"sessions\":%d,\"mean_return\":%.6g,\"std_return\":%.6g,"
      "\"p_goal\":%.6g,\"mean_steps_to_goal\":%.6g,\"steps_to_goal_per_episode\":%.6g}",
      absl::CHexEscape(actor_id), accepted_episodes, accepted_steps, unacknowledged, dropped,
      rejected, sessions, figures.mean_return, figures.std_return, figures.p_goal,
      figures.mean_steps_to_goal, figures.steps_to_goal_per_episode);
}

void WriteActorMetrics(const v1::ActorStatusResponse& s, metrics::MetricsWriter& w) {
  const metrics::Labels id = {{"actor", s.actor_id()}};
  w.Counter("mpdqn_actor_steps_total", "Environment steps of acknowledged episodes",
            static_cast<double>(s.steps_submitted()), id);
  w.Counter("mpdqn_actor_episodes_total", "Episodes the learner acknowledged as accepted",
            static_cast<double>(s.episodes_submitted()), id);
  w.Counter("mpdqn_actor_episodes_dropped_total", "Episodes lost with an env-server session",
            static_cast<double>(s.episodes_dropped()), id);
  w.Counter("mpdqn_actor_episodes_rejected_total", "Episodes the learner refused",
            static_cast<double>(s.episodes_rejected()), id);
  w.Counter("mpdqn_actor_reconnects_total", "Env-server sessions opened after the first",
            s.sessions_opened() > 0 ? static_cast<double>(s.sessions_opened() - 1) : 0.0, id);
  w.Gauge("mpdqn_actor_policy_version",
          "Policy version the actor acts with (lag: the learner's mpdqn_learner_policy_version "
          "minus this)",
          static_cast<double>(s.policy_version()), id);
  w.Gauge("mpdqn_actor_epsilon", "Exploration rate", s.epsilon(), id);
  w.Gauge("mpdqn_actor_steps_per_second", "Environment steps per second", s.steps_per_second(), id);
  w.Gauge("mpdqn_actor_recent_return", "Return of the last 100 episodes", s.recent_return(), id);
}

namespace {

EpisodeSinkConfig SinkConfigFor(const ActorConfig& config) {
  EpisodeSinkConfig c;
  c.channel = config.learner;
  c.actor_id = config.actor_id;
  c.evaluation = config.evaluation;
  c.window = config.submit_window;
  c.ack_timeout = config.ack_timeout;
  c.backoff = config.backoff;
  c.ack_log = config.ack_log;
  return c;
}

// An actor's episode loop over its sessions (a StepObserver of each session's Collector): the
// policy it acts with, refreshed from the watcher before each step; the finished episodes and
// pieces it hands to the sink, one request per vector step; the figures it keeps.
class ActorLoop final : public StepObserver {
 public:
  ActorLoop(const ActorConfig& config, const std::atomic<bool>& stop, PolicyWatcher* watcher,
            EpisodeSink* sink, const nets::NetworkConfig& networks, ActorFigures* figures,
            ActorSummary* summary, Backoff* backoff)
      : config_(config), stop_(stop), watcher_(watcher), sink_(sink), policy_(networks),
        figures_(figures), summary_(summary), backoff_(backoff),
        pieces_(config.num_envs, config.evaluation ? 0 : config.piece_steps, sink) {
    ApplyNewest();
  }

  // Opens a session on `server` and plays it until the quota, a stop or a failure; false (the
  // caller backs off) when it could not be opened or failed.
  bool PlayOn(const ChannelConfig& server) {
    v1::OpenSessionRequest open = OpenRequestFor(config_.domain, config_.domain_options,
                                                 config_.num_envs,
                                                 seeds::ActorSession(config_.seed, summary_->sessions));
    const int64_t session = summary_->sessions++;
    auto env = RemoteEnvironment::Open(server, open, config_.env_connect_timeout);
    absl::Status s = env.ok() ? PolicyActor::CheckCompatible(policy_, (*env)->opened())
                              : env.status();
    if (!s.ok()) {
      spdlog::warn("env server {}: {}; retrying", server.target, s.ToString());
      return false;
    }
    spdlog::info("{}: session with {} envs on {} ({})", config_.actor_id, config_.num_envs,
                 server.target, (*env)->spec().id());
    {
      absl::MutexLock lock(&figures_->mu);
      figures_->status.set_sessions_opened(summary_->sessions);
      figures_->status.set_env_server(server.target);
    }
    PolicyActor acting(policy_, (*env)->opened(), config_.exploration,
                       seeds::ActorExploration(config_.seed, session));
    Collector collector(&acting, env->get());
    acting_ = &acting;
    collector_ = &collector;
    pieces_.AbandonOpen();  // fresh keys for the session's first episodes
    // An evaluation with a fixed number of episodes takes each environment's first ones
    // (short episodes are not over-counted); training takes the first to end.
    const int64_t left = config_.max_episodes - summary_->episodes;
    EpisodeQuota quota = config_.max_episodes == 0 ? EpisodeQuota::Unlimited()
                         : config_.evaluation ? EpisodeQuota::PerEnvironment(config_.num_envs, left)
                                              : EpisodeQuota::Total(left);
    s = collector.Run(&quota, this, &stop_);
    pieces_.AbandonOpen();
    acting_ = nullptr;
    collector_ = nullptr;
    if (s.ok()) return true;
    summary_->dropped += config_.num_envs;
    Publish();
    spdlog::warn("env server {}: {}; {} episodes in flight dropped ({} so far)", server.target,
                 s.ToString(), config_.num_envs, summary_->dropped);
    return false;
  }

  double BeforeAct() override {
    ApplyNewest();
    collector_->set_policy_version(applied_version_);
    return config_.evaluation ? -1.0 : epsilon_;
  }

  bool AfterStep(const std::vector<FinishedEpisode>& finished) override {
    backoff_->Reset();  // the session works: the next failure starts the backoff afresh
    for (const FinishedEpisode& f : finished) {
      if (!pieces_.Finish(f)) continue;
      ++summary_->episodes;
      tally_.Add(f.summary);
      figures_->steps.Add(f.episode.length());
      Publish();
      {
        absl::MutexLock lock(&figures_->mu);
        figures_->recent.Add(f.summary.episode_return, f.summary.goal, f.summary.length);
      }
      if (config_.evaluation && summary_->episodes % config_.eval_round == 0) {
        if (!sink_->Send()) return false;
        const absl::Time until = absl::Now() + config_.eval_pause;
        while (!stop_ && absl::Now() < until) absl::SleepFor(absl::Milliseconds(100));
      }
    }
    pieces_.AddPieces(*acting_, applied_version_);
    return sink_->Send();  // what this vector step produced travels in one request
  }

  void Publish() {
    absl::MutexLock lock(&figures_->mu);
    const auto [accepted_episodes, accepted_steps] = sink_->accepted();
    figures_->status.set_episodes_submitted(accepted_episodes);
    figures_->status.set_steps_submitted(accepted_steps);
    figures_->status.set_episodes_rejected(sink_->rejected());
    figures_->status.set_episodes_dropped(summary_->dropped);
    figures_->status.set_policy_version(applied_version_);
    figures_->status.set_epsilon(config_.evaluation ? 0.0 : epsilon_);
  }
  EvaluationResult Tally() const { return tally_.Result(); }

 private:
  void ApplyNewest() {
    const uint64_t before = applied_version_;
    if (absl::Status s = watcher_->ApplyNewest(policy_, &applied_version_, &epsilon_); !s.ok()) {
      spdlog::error("cannot apply policy {} (keeping version {}): {}", applied_version_, before,
                    s.ToString());
    }
  }

  const ActorConfig& config_;
  const std::atomic<bool>& stop_;
  PolicyWatcher* const watcher_;
  EpisodeSink* const sink_;
  nets::PolicyNetworks policy_;
  ActorFigures* const figures_;
  ActorSummary* const summary_;
  Backoff* const backoff_;
  EpisodePieces pieces_;
  EvaluationTally tally_;  // the episodes this actor finished, in mpdqn-train's figures
  uint64_t applied_version_ = ~uint64_t{0};
  double epsilon_ = 1.0;
  PolicyActor* acting_ = nullptr;  // the session being played
  Collector* collector_ = nullptr;
};

}  // namespace

absl::StatusOr<ActorSummary> RunActor(const ActorConfig& config, const std::atomic<bool>& stop,
                                      ActorFigures* figures) {
  MPDQN_RETURN_IF_ERROR(config.Validate());
  if (!config.ack_log.empty() && !std::ofstream(config.ack_log, std::ios::app)) {
    return absl::InvalidArgumentError(absl::StrCat("cannot write the ack log '", config.ack_log, "'"));
  }
  ActorFigures own_figures;
  if (!figures) figures = &own_figures;
  {
    absl::MutexLock lock(&figures->mu);
    figures->status.set_actor_id(config.actor_id);
    figures->status.set_evaluation(config.evaluation);
    figures->status.set_num_envs(config.num_envs);
  }
  PolicyWatcher watcher({config.learner, config.actor_id, config.backoff}, &stop);
  EpisodeSink sink(SinkConfigFor(config), &stop);
  ActorSummary summary;
  while (!stop && !watcher.WaitForWeights(absl::Seconds(5))) {
    spdlog::info("waiting for a policy from {}", config.learner.target);
  }
  if (stop) return summary;
  MPDQN_ASSIGN_OR_RETURN(nets::NetworkConfig networks, ArchitectureFromProto(watcher.architecture()));
  Backoff backoff(config.seed, &stop, config.backoff);
  ActorLoop loop(config, stop, &watcher, &sink, networks, figures, &summary, &backoff);
  while (!stop && (config.max_episodes == 0 || summary.episodes < config.max_episodes)) {
    // A session that fails (at once or later) is reopened after the backoff, never in a loop.
    if (!loop.PlayOn(config.env_servers[summary.sessions % config.env_servers.size()])) {
      backoff.Wait();
    }
  }
  sink.Send();  // anything built before a stop or a broken session
  // Wait for the acknowledgements of what is written (briefly after a stop).
  if (!sink.Flush(absl::Now() + (stop ? config.stop_flush : config.final_flush))) {
    spdlog::warn("{}: {} episodes were written but not acknowledged by the learner",
                 config.actor_id, sink.unacknowledged());
  }
  loop.Publish();
  std::tie(summary.accepted_episodes, summary.accepted_steps) = sink.accepted();
  summary.unacknowledged = sink.unacknowledged();
  summary.rejected = sink.rejected();
  summary.figures = loop.Tally();
  spdlog::info("{}: {} episodes ({} steps) accepted by the learner, {} in-flight episodes "
               "dropped, {} rejected, {} sessions", config.actor_id, summary.accepted_episodes,
               summary.accepted_steps, summary.dropped, summary.rejected, summary.sessions);
  watcher.Stop();
  return summary;
}

}  // namespace mpdqn::actor
