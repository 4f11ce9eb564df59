// Trainer: single-process training, the deterministic, seedable path — the same
// LocalEnvironment (the env server's session logic), PolicyActor and LearnerCore the service
// uses, wired together without RPC. mpdqn-train and the tests run it.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "actor/environment.h"
#include "actor/evaluation.h"
#include "actor/exploration.h"
#include "common/options.h"
#include "learner/training/learner_core.h"

namespace mpdqn::learner {

struct TrainerConfig {
  std::string domain = "platform";
  OptionMap domain_options;  // keys "domain.<option>" of the config file
  int64_t episodes = 2000;
  uint64_t seed = 1;
  int num_envs = 1;
  int eval_episodes = 1000;  // final greedy evaluation
  int eval_every = 0;        // episodes between periodic evaluations (0 = none)
  int periodic_eval_episodes = 100;
  int eval_envs = 100;
  // true: each transition enters the replay as it happens and the owed updates run after every
  // action (the reference's PDQNAgent.step loop; one-step targets only). false: whole episodes
  // are inserted when they end, then their updates run (needed for mixed n-step targets).
  // Key `replay_insert` = auto (step when beta = 0, else episode) | step | episode.
  bool per_step = true;
  LearnerCoreConfig core;
  actor::ExplorationConfig exploration;
};

// Builds the whole config from preset options (see deploy/configs/README.md); the domain is
// opened once to size the networks. Unknown keys are an error.
absl::StatusOr<TrainerConfig> TrainerConfigFrom(const OptionMap& options);

// One finished training episode, in the order episodes are counted.
struct EpisodeRecord {
  int64_t index = 0;  // 1-based
  double episode_return = 0.0;
  int length = 0;
  bool goal = false;
  double epsilon = 0.0;  // ε it was played with (at its last action)
};

struct TrainProgress {
  int64_t episodes = 0, steps = 0, updates = 0;
  double recent_return = 0.0, recent_p_goal = 0.0;  // over the last 100 episodes
  double epsilon = 0.0, q_loss = 0.0, elapsed_s = 0.0;
  double eval_s = 0.0;  // of elapsed_s, the time spent in periodic evaluations
};

class Trainer {
 public:
  static absl::StatusOr<std::unique_ptr<Trainer>> Create(const TrainerConfig& config,
                                                         torch::Device device);

  // Trains for config.episodes episodes. `on_progress` is called about every
  // `progress_every_s` seconds and at the end; `on_eval` after each periodic evaluation.
  absl::Status Train(double progress_every_s,
                     const std::function<void(const TrainProgress&)>& on_progress,
                     const std::function<void(const TrainProgress&,
                                              const actor::EvaluationResult&)>& on_eval = {},
                     const std::function<void(const EpisodeRecord&)>& on_episode = {},
                     const std::function<void(const Episode&, int64_t t, bool ended)>&
                         on_transition = {});
  // Greedy evaluation on environments seeded apart from the training ones.
  absl::StatusOr<actor::EvaluationResult> Evaluate(int episodes);

  LearnerCore& core() { return *core_; }
  const TrainerConfig& config() const { return config_; }

 private:
  Trainer(const TrainerConfig& config, torch::Device device,
          std::unique_ptr<actor::LocalEnvironment> env);

  TrainerConfig config_;
  std::unique_ptr<actor::LocalEnvironment> env_;
  std::unique_ptr<LearnerCore> core_;
};

}  // namespace mpdqn::learner
