// mpdqn-train: one process, one domain, one agent — the deterministic, seedable path. It wires
// the same libraries as the distributed service (LocalEnvironment = the env server's session
// logic, PolicyActor, LearnerCore) without RPC.
//   mpdqn-train --config deploy/configs/platform_mpdqn.conf --set episodes=3000 --seed 1
#include <cstdio>
#include <deque>
#include <fstream>
#include <numeric>

#include <torch/cuda.h>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/match.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "actor/environment.h"
#include "actor/evaluation.h"
#include "actor/policy_actor.h"
#include "common/config_file.h"
#include "common/logging.h"
#include "common/nets/network_options.h"
#include "common/nets/runtime.h"
#include "common/status.h"
#include "learner/agents/agent_options.h"
#include "learner/training/learner_core.h"
#include "spdlog/spdlog.h"

ABSL_FLAG(std::string, config, "", "Preset file (deploy/configs/*.conf).");
ABSL_FLAG(std::string, set, "", "Overrides, 'key=value,key=value' (applied after --config).");
ABSL_FLAG(int64_t, seed, -1, "Run seed (overrides the preset's `seed`).");
ABSL_FLAG(int64_t, episodes, -1, "Training episodes (overrides the preset's `episodes`).");
ABSL_FLAG(std::string, metrics, "", "JSON-lines metrics file (progress and evaluations).");
ABSL_FLAG(std::string, save, "", "Write the final agent checkpoint here.");
ABSL_FLAG(std::string, load, "", "Start from this agent checkpoint.");
ABSL_FLAG(std::string, device, "auto", "auto, cpu or cuda.");
ABSL_FLAG(int, threads, 1, "Torch intra-op threads.");
ABSL_FLAG(double, progress_every_s, 5.0, "Seconds between progress lines.");

namespace mpdqn {
namespace {

struct TrainOptions {
  std::string domain;
  OptionMap domain_options;
  int64_t episodes = 0;
  uint64_t seed = 0;
  int num_envs = 1;
  int eval_episodes = 1000;
  int eval_every = 0;
  int eval_envs = 100;
};

absl::StatusOr<torch::Device> PickDevice(const std::string& name) {
  if (name == "cpu") return torch::Device(torch::kCPU);
  const bool cuda = torch::cuda::is_available();
  if (name == "cuda") {
    if (!cuda) {
      return absl::FailedPreconditionError(
          "--device=cuda but this LibTorch has no CUDA support or no GPU is visible");
    }
    return torch::Device(torch::kCUDA);
  }
  if (name == "auto") return cuda ? torch::Device(torch::kCUDA) : torch::Device(torch::kCPU);
  return absl::InvalidArgumentError("--device must be auto, cpu or cuda");
}

class Metrics {
 public:
  explicit Metrics(const std::string& path) {
    if (!path.empty()) out_.open(path, std::ios::app);
  }
  void Write(const std::string& json) {
    if (out_.is_open()) {
      out_ << json << "\n";
      out_.flush();
    }
  }

 private:
  std::ofstream out_;
};

std::string EvalJson(const char* kind, int64_t episodes, int64_t updates,
                     const actor::EvaluationResult& e) {
  return absl::StrFormat(
      "{\"kind\":\"%s\",\"train_episodes\":%d,\"updates\":%d,\"eval_episodes\":%d,"
      "\"mean_return\":%.6f,\"std_return\":%.6f,\"p_goal\":%.4f,\"mean_steps_to_goal\":%.3f,"
      "\"mean_length\":%.3f,\"eval_seconds\":%.2f}",
      kind, episodes, updates, e.episodes, e.mean_return, e.std_return, e.p_goal,
      e.mean_steps_to_goal, e.mean_length, e.seconds);
}

absl::Status Run() {
  OptionMap options;
  if (!absl::GetFlag(FLAGS_config).empty()) {
    ASSIGN_OR_RETURN(options, LoadConfigFile(absl::GetFlag(FLAGS_config)));
  }
  RETURN_IF_ERROR(ApplyOverrides(absl::GetFlag(FLAGS_set), &options));
  if (absl::GetFlag(FLAGS_seed) >= 0) options["seed"] = std::to_string(absl::GetFlag(FLAGS_seed));
  if (absl::GetFlag(FLAGS_episodes) >= 0) {
    options["episodes"] = std::to_string(absl::GetFlag(FLAGS_episodes));
  }
  OptionReader r(options);
  TrainOptions t;
  ASSIGN_OR_RETURN(t.domain, r.String("domain", "platform"));
  for (const auto& [key, value] : options) {
    if (absl::StartsWith(key, "domain.")) {
      t.domain_options[key.substr(7)] = value;
      r.String(key, "").IgnoreError();  // mark used
    }
  }
  ASSIGN_OR_RETURN(int episodes, r.Int("episodes", 2000, 1, 1 << 30));
  t.episodes = episodes;
  ASSIGN_OR_RETURN(int seed, r.Int("seed", 1, 0, 1 << 30));
  t.seed = static_cast<uint64_t>(seed);
  ASSIGN_OR_RETURN(t.num_envs, r.Int("num_envs", 1, 1, 4096));
  ASSIGN_OR_RETURN(t.eval_episodes, r.Int("eval_episodes", 1000, 0, 1 << 30));
  ASSIGN_OR_RETURN(t.eval_every, r.Int("eval_every", 0, 0, 1 << 30));
  ASSIGN_OR_RETURN(t.eval_envs, r.Int("eval_envs", 100, 1, 4096));

  nets::ConfigureTorchRuntime(absl::GetFlag(FLAGS_threads));
  torch::manual_seed(t.seed);
  ASSIGN_OR_RETURN(torch::Device device, PickDevice(absl::GetFlag(FLAGS_device)));

  v1::OpenSessionRequest open;
  open.set_domain(t.domain);
  open.set_num_envs(t.num_envs);
  open.set_seed(t.seed);
  for (const auto& [k, v] : t.domain_options) (*open.mutable_options())[k] = v;
  ASSIGN_OR_RETURN(std::unique_ptr<actor::LocalEnvironment> env, actor::LocalEnvironment::Open(open));
  const v1::DomainSpec& spec = env->spec();
  std::vector<int64_t> param_sizes;
  for (const auto& a : spec.actions()) param_sizes.push_back(a.parameters_size());

  learner::LearnerCoreConfig core_config;
  core_config.seed = t.seed;
  ASSIGN_OR_RETURN(nets::NetworkConfig networks,
                   nets::NetworkConfigFrom(r, spec.observation_size(), param_sizes));
  ASSIGN_OR_RETURN(core_config.agent, learner::AgentConfigFrom(r, networks));
  ASSIGN_OR_RETURN(core_config.replay, learner::ReplayConfigFrom(r, core_config.agent));
  RETURN_IF_ERROR(learner::RateLimitFrom(r, &core_config));
  ASSIGN_OR_RETURN(actor::ExplorationConfig exploration, actor::ExplorationConfigFrom(r));
  RETURN_IF_ERROR(r.CheckAllUsed());

  learner::LearnerCore core(core_config, device);
  if (!absl::GetFlag(FLAGS_load).empty()) RETURN_IF_ERROR(core.agent().Load(absl::GetFlag(FLAGS_load)));
  actor::PolicyActor acting(core.agent().online(), env->opened(), exploration, t.seed + 17);
  Metrics metrics(absl::GetFlag(FLAGS_metrics));
  spdlog::info("mpdqn-train: {} on {} ({} envs), {} episodes, seed {}, device {}",
               nets::AlgorithmName(networks.algorithm), spec.id(), t.num_envs, t.episodes, t.seed,
               device.str());

  auto evaluate = [&](int n) -> absl::StatusOr<actor::EvaluationResult> {
    v1::OpenSessionRequest eval_open = open;
    eval_open.set_num_envs(std::min(n, t.eval_envs));
    eval_open.set_seed(t.seed + 1000003);  // evaluation environments never share training seeds
    ASSIGN_OR_RETURN(auto eval_env, actor::LocalEnvironment::Open(eval_open));
    return actor::EvaluateGreedy(core.agent().online(), eval_env.get(), n);
  };

  int64_t episodes_done = 0, steps = 0;
  std::deque<double> recent;  // returns of the last 100 episodes
  std::deque<int> recent_goals;
  v1::StepRequest request;
  v1::StepResponse response;
  std::vector<Episode> finished;
  std::vector<std::pair<int, actor::EpisodeSummary>> summaries;
  const absl::Time start = absl::Now();
  absl::Time last_print = start;
  int64_t last_updates = 0;
  while (episodes_done < t.episodes) {
    const double epsilon = exploration.epsilon.Value(episodes_done);
    acting.Act(epsilon, &request);
    RETURN_IF_ERROR(env->Step(request, &response));
    steps += t.num_envs;
    finished.clear();
    summaries.clear();
    acting.Observe(response, &finished, &summaries);
    for (size_t i = 0; i < finished.size() && episodes_done < t.episodes; ++i) {
      RETURN_IF_ERROR(core.InsertEpisode(finished[i]));
      ++episodes_done;
      recent.push_back(summaries[i].second.episode_return);
      recent_goals.push_back(summaries[i].second.goal);
      if (recent.size() > 100) {
        recent.pop_front();
        recent_goals.pop_front();
      }
      core.RunOwedUpdates();
      if (t.eval_every > 0 && episodes_done % t.eval_every == 0 && episodes_done < t.episodes) {
        ASSIGN_OR_RETURN(auto e, evaluate(std::min(t.eval_episodes, 100)));
        metrics.Write(EvalJson("periodic_eval", episodes_done, core.updates(), e));
        spdlog::info("eval after {} episodes: return {:.4f}, P(goal) {:.3f}", episodes_done,
                     e.mean_return, e.p_goal);
      }
    }
    const absl::Time now = absl::Now();
    if (now - last_print >= absl::Seconds(absl::GetFlag(FLAGS_progress_every_s)) ||
        episodes_done >= t.episodes) {
      const double elapsed = absl::ToDoubleSeconds(now - start);
      const double ups = (core.updates() - last_updates) / absl::ToDoubleSeconds(now - last_print);
      last_updates = core.updates();
      last_print = now;
      const double mean = recent.empty() ? 0.0
                          : std::accumulate(recent.begin(), recent.end(), 0.0) / recent.size();
      const double goals = recent.empty() ? 0.0
                           : std::accumulate(recent_goals.begin(), recent_goals.end(), 0.0) /
                                 recent_goals.size();
      const double eta = episodes_done ? elapsed * (t.episodes - episodes_done) / episodes_done : 0;
      std::fprintf(stderr,
                   "[train] episode %lld/%lld  return(100) %.4f  P(goal)(100) %.2f  eps %.3f  "
                   "updates %lld (%.0f/s)  replay %lld  steps %lld  %.0fs  ETA %.0fs\n",
                   static_cast<long long>(episodes_done), static_cast<long long>(t.episodes), mean,
                   goals, epsilon, static_cast<long long>(core.updates()), ups,
                   static_cast<long long>(core.replay().size()), static_cast<long long>(steps),
                   elapsed, eta);
      metrics.Write(absl::StrFormat(
          "{\"kind\":\"progress\",\"episodes\":%d,\"steps\":%d,\"updates\":%d,"
          "\"recent_return\":%.6f,\"recent_p_goal\":%.4f,\"epsilon\":%.5f,\"q_loss\":%.6g,"
          "\"updates_per_s\":%.1f,\"elapsed_s\":%.2f}",
          episodes_done, steps, core.updates(), mean, goals, epsilon, core.last_update().q_loss,
          ups, elapsed));
    }
  }
  const double train_seconds = absl::ToDoubleSeconds(absl::Now() - start);
  spdlog::info("training done: {} episodes, {} steps, {} updates in {:.1f} s", episodes_done, steps,
               core.updates(), train_seconds);
  if (!absl::GetFlag(FLAGS_save).empty()) {
    RETURN_IF_ERROR(core.agent().Save(absl::GetFlag(FLAGS_save)));
    spdlog::info("saved agent to {}", absl::GetFlag(FLAGS_save));
  }
  if (t.eval_episodes > 0) {
    ASSIGN_OR_RETURN(auto e, evaluate(t.eval_episodes));
    metrics.Write(EvalJson("final_eval", episodes_done, core.updates(), e));
    std::printf(
        "final greedy evaluation (%d episodes, no exploration): mean return %.4f ± %.4f, "
        "P(goal) %.3f, steps to goal %.2f; train time %.1f s, %lld updates\n",
        e.episodes, e.mean_return, e.std_return, e.p_goal, e.mean_steps_to_goal, train_seconds,
        static_cast<long long>(core.updates()));
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace mpdqn

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "Single-process training.\n  mpdqn-train --config deploy/configs/platform_mpdqn.conf");
  absl::ParseCommandLine(argc, argv);
  mpdqn::InitLogging("info").IgnoreError();
  absl::Status s = mpdqn::Run();
  if (!s.ok()) {
    spdlog::critical("mpdqn-train: {}", s.ToString());
    return 2;
  }
  return 0;
}
