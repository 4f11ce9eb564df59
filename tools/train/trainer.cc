#include "tools/train/trainer.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "actor/collector.h"
#include "common/episode_window.h"
#include "common/status.h"
#include "common/seeds.h"

namespace mpdqn::learner {
namespace {

v1::OpenSessionRequest OpenRequest(const TrainerConfig& c, int num_envs, uint64_t seed) {
  return actor::OpenRequestFor(c.domain, c.domain_options, num_envs, seed);
}

}  // namespace

absl::StatusOr<TrainerConfig> TrainerConfigFrom(const OptionMap& options) {
  TrainerConfig domain_only;
  MPDQN_RETURN_IF_ERROR(PresetDomainFrom(options, &domain_only.domain, &domain_only.domain_options));
  MPDQN_ASSIGN_OR_RETURN(auto probe, actor::LocalEnvironment::Open(OpenRequest(domain_only, 1, 1)));
  return PresetFrom(options, probe->spec());
}

absl::StatusOr<std::unique_ptr<Trainer>> Trainer::Create(const TrainerConfig& config,
                                                         torch::Device device) {
  MPDQN_RETURN_IF_ERROR(config.core.Validate());
  MPDQN_RETURN_IF_ERROR(config.exploration.Validate());
  MPDQN_ASSIGN_OR_RETURN(auto env, actor::LocalEnvironment::Open(
                                 OpenRequest(config, config.num_envs, config.seed)));
  return std::unique_ptr<Trainer>(new Trainer(config, device, std::move(env)));
}

Trainer::Trainer(const TrainerConfig& config, torch::Device device,
                 std::unique_ptr<actor::LocalEnvironment> env)
    : config_(config),
      env_(std::move(env)),
      core_(std::make_unique<LearnerCore>(config.core, device)) {}

absl::StatusOr<actor::EvaluationResult> Trainer::Evaluate(int episodes) {
  // Evaluation environments never share the training environments' seeds.
  MPDQN_ASSIGN_OR_RETURN(auto env, actor::LocalEnvironment::Open(OpenRequest(
                                 config_, std::min(episodes, config_.eval_envs),
                                 seeds::TrainerEvaluation(config_.seed))));
  return actor::EvaluateGreedy(core_->agent().online(), env.get(), episodes);
}

absl::Status Trainer::Train(
    double progress_every_s, const std::function<void(const TrainProgress&)>& on_progress,
    const std::function<void(const TrainProgress&, const actor::EvaluationResult&)>& on_eval,
    const std::function<void(const EpisodeRecord&)>& on_episode,
    const std::function<void(const Episode&, int64_t, bool)>& on_transition,
    const std::function<void()>& on_act) {
  // In one process the actor acts with the learner's online networks themselves.
  actor::PolicyActor acting(core_->agent().online(), env_->opened(), config_.exploration,
                            seeds::TrainerExploration(config_.seed));
  TrainProgress p;
  EpisodeWindow recent;
  actor::Collector collector(&acting, env_.get());
  // The budget counts the first episodes to end (if more end in one step than fit).
  actor::EpisodeQuota quota = actor::EpisodeQuota::Total(config_.episodes);
  v1::StepRequest request;
  std::vector<actor::FinishedEpisode> finished;
  std::vector<int> finished_of_env(acting.num_envs(), -1);
  const absl::Time start = absl::Now();
  absl::Time last_report = start;
  auto report = [&] {
    p.updates = core_->updates();
    p.q_loss = core_->last_update().q_loss;
    p.elapsed_s = absl::ToDoubleSeconds(absl::Now() - start);
    p.recent_return = recent.mean_return();
    p.recent_p_goal = recent.p_goal();
    if (on_progress) on_progress(p);
  };
  // The reference's order of events (run_*_pdqn.py with PDQNAgent.step): act; step; choose the
  // next action with the current weights; store; update; ε moves at each episode's end — and
  // after an episode's last step, store and update first, then choose the next episode's first
  // action (end_episode, reset, act). With several environments, a vector step in which any
  // episode ended stores and updates before acting.
  p.epsilon = config_.exploration.epsilon.Value(0);
  auto act = [&] {
    acting.Act(p.epsilon, &request);
    if (on_act) on_act();
  };
  act();
  while (p.episodes < config_.episodes && !p.target_reached) {
    MPDQN_RETURN_IF_ERROR(collector.Step(request, &quota, &finished));
    p.steps += acting.num_envs();
    const int64_t before = p.episodes;
    const double played_with = p.epsilon;
    p.episodes = quota.taken();
    // The counted episodes are the first ones of `finished`.
    const size_t counted = static_cast<size_t>(p.episodes - before);
    p.epsilon = config_.exploration.epsilon.Value(p.episodes);
    const bool act_first = !(config_.per_step && !finished.empty());
    if (act_first && p.episodes < config_.episodes) act();
    if (config_.per_step) {
      std::fill(finished_of_env.begin(), finished_of_env.end(), -1);
      for (size_t i = 0; i < finished.size(); ++i) finished_of_env[finished[i].env] = static_cast<int>(i);
      for (int env = 0; env < acting.num_envs(); ++env) {
        const int f = finished_of_env[env];
        const Episode& e = f >= 0 ? finished[f].episode : acting.episode_in_progress(env);
        MPDQN_RETURN_IF_ERROR(core_->InsertTransition(e, e.length() - 1, /*ended=*/f >= 0));
        if (on_transition) on_transition(e, e.length() - 1, f >= 0);
        core_->RunOwedUpdates();
      }
    } else {
      for (size_t i = 0; i < counted; ++i) {
        MPDQN_RETURN_IF_ERROR(core_->InsertEpisode(finished[i].episode));
        core_->RunOwedUpdates();
      }
    }
    if (!act_first && p.episodes < config_.episodes) act();
    for (size_t i = 0; i < counted; ++i) {
      const actor::EpisodeSummary& s = finished[i].summary;
      recent.Add(s.episode_return, s.goal, s.length);
      if (on_episode) {
        on_episode(EpisodeRecord{before + static_cast<int64_t>(i) + 1, s.episode_return, s.length,
                                 s.goal, played_with});
      }
    }
    if (config_.eval_every > 0 && counted > 0 &&
        before / config_.eval_every != p.episodes / config_.eval_every &&
        p.episodes < config_.episodes) {
      const absl::Time eval_start = absl::Now();
      MPDQN_ASSIGN_OR_RETURN(auto e, Evaluate(config_.periodic_eval_episodes));
      p.eval_s += absl::ToDoubleSeconds(absl::Now() - eval_start);
      p.updates = core_->updates();
      p.elapsed_s = absl::ToDoubleSeconds(absl::Now() - start);
      if (config_.has_target && e.mean_return >= config_.target_eval_return) {
        p.target_reached = true;
        p.target_elapsed_s = p.elapsed_s;
      }
      if (on_eval) on_eval(p, e);
    }
    if (absl::Now() - last_report >= absl::Seconds(progress_every_s)) {
      last_report = absl::Now();
      report();
    }
  }
  report();
  return absl::OkStatus();
}

}  // namespace mpdqn::learner
