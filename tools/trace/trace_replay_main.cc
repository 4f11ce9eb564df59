// mpdqn-trace-replay: replays a training trace recorded from the reference implementation
// through this project's agent, event by event, and reports where the two part.
//   mpdqn-trace-replay --trace trace_seed1.jsonl --config deploy/configs/platform_mpdqn.conf
// The trace (JSON lines) holds: {"kind":"init","actor":[...],"actor_param":[...]} (the
// reference's initial Q-network and parameter-actor tensors, named_parameters() order, each
// {"name","shape","trainable","data"}); one {"kind":"step", "state", "greedy_params", "q",
// "random", "action", "params", "reward", "next_state", "terminal", "episode"} per transition;
// one {"kind":"update", "indices", "loss_q", "actor":{"sum","sum_sq"}, "actor_param":{...}}
// per optimiser update (indices relative to the oldest stored transition, as the reference's
// RingBuffer); optional {"kind":"weights","after_update":n,...} full snapshots.
// The replay stores the recorded transitions, runs each recorded minibatch through
// Agent::Update, and compares: the greedy parameters and Q values the reference computed at
// each step against ours from the same weights history, the weight sums after every update,
// and the full snapshots. Prints a line every --report_every updates and the first divergence.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/strings/str_cat.h"
#include "common/config_file.h"
#include "common/logging.h"
#include "common/nets/runtime.h"
#include "common/status.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"
#include "learner/agents/agent.h"
#include "learner/single_process/trainer.h"

ABSL_FLAG(std::string, trace, "", "Reference trace (JSON lines).");
ABSL_FLAG(std::string, config, "deploy/configs/platform_mpdqn.conf", "Preset of the traced run.");
ABSL_FLAG(std::string, set, "", "Overrides, 'key=value,...'.");
ABSL_FLAG(int64_t, report_every, 1000, "Updates between report lines.");
ABSL_FLAG(int64_t, max_updates, -1, "Stop after this many updates (-1: all).");

namespace mpdqn {
namespace {

using google::protobuf::ListValue;
using google::protobuf::Struct;
using google::protobuf::Value;

const Value& F(const Struct& s, const char* key) {
  static const Value kNull;
  auto it = s.fields().find(key);
  return it == s.fields().end() ? kNull : it->second;
}
std::vector<float> Floats(const Value& v) {
  std::vector<float> out;
  for (const Value& x : v.list_value().values()) out.push_back(static_cast<float>(x.number_value()));
  return out;
}

absl::Status LoadInto(const ListValue& list, torch::nn::Module& module) {
  auto params = module.parameters();
  if (static_cast<size_t>(list.values_size()) != params.size()) {
    return absl::InvalidArgumentError(absl::StrCat("trace has ", list.values_size(),
                                                   " tensors, module ", params.size()));
  }
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < params.size(); ++i) {
    const Struct& t = list.values(i).struct_value();
    std::vector<float> data = Floats(F(t, "data"));
    if (static_cast<int64_t>(data.size()) != params[i].numel()) {
      return absl::InvalidArgumentError(absl::StrCat("tensor ", F(t, "name").string_value(),
                                                     ": ", data.size(), " values, module ",
                                                     params[i].numel()));
    }
    params[i].copy_(torch::tensor(data).view(params[i].sizes()));
  }
  return absl::OkStatus();
}

std::pair<double, double> Sums(torch::nn::Module& module) {
  double sum = 0, sum_sq = 0;
  for (const torch::Tensor& p : module.parameters()) {
    torch::Tensor d = p.detach().to(torch::kFloat64);
    sum += d.sum().item<double>();
    sum_sq += d.pow(2).sum().item<double>();
  }
  return {sum, sum_sq};
}

double MaxAbsDiff(const ListValue& list, torch::nn::Module& module) {
  auto params = module.parameters();
  double worst = 0;
  for (size_t i = 0; i < params.size() && i < static_cast<size_t>(list.values_size()); ++i) {
    std::vector<float> want = Floats(F(list.values(i).struct_value(), "data"));
    torch::Tensor got = params[i].detach().flatten().contiguous();
    const float* g = got.data_ptr<float>();
    for (size_t j = 0; j < want.size(); ++j) worst = std::max(worst, std::fabs(double(g[j]) - want[j]));
  }
  return worst;
}

absl::Status Run() {
  OptionMap options;
  ASSIGN_OR_RETURN(options, LoadConfigFile(absl::GetFlag(FLAGS_config)));
  RETURN_IF_ERROR(ApplyOverrides(absl::GetFlag(FLAGS_set), &options));
  nets::ConfigureTorchRuntime(1);
  ASSIGN_OR_RETURN(learner::TrainerConfig config, learner::TrainerConfigFrom(options));
  std::unique_ptr<learner::Agent> agent = learner::MakeAgent(config.core.agent, torch::kCPU, 1);
  learner::ReplayConfig rc = config.core.replay;
  rc.max_episode_length = 0;
  learner::ReplayMemory replay(rc);
  const int s = rc.observation_size, p = rc.parameter_size;

  std::ifstream in(absl::GetFlag(FLAGS_trace));
  if (!in) return absl::NotFoundError("cannot open --trace");
  std::string line;
  int64_t steps = 0, updates = 0, greedy_compared = 0, argmax_differs = 0;
  double worst_q = 0, worst_x = 0, worst_sum = 0;
  int64_t first_sum_divergence = -1;
  // The reference chooses the next action before it updates on the current transition, so the
  // greedy output to compare with step k+1 is ours for s_{k+1} before update k.
  torch::Tensor pending_x, pending_q;
  bool have_pending = false;
  learner::Batch batch;
  std::vector<int64_t> indices;
  auto predict = [&](const std::vector<float>& state) {
    torch::NoGradGuard no_grad;
    torch::Tensor st = torch::tensor(state).view({1, s});
    nets::GreedyActions g = agent->online()->Act(st);
    pending_x = g.params.flatten().clone();
    pending_q = g.values.flatten().clone();
    have_pending = true;
  };
  while (std::getline(in, line)) {
    Struct r;
    if (!google::protobuf::util::JsonStringToMessage(line, &r).ok()) {
      return absl::InvalidArgumentError(absl::StrCat("bad JSON line: ", line.substr(0, 80)));
    }
    const std::string kind = F(r, "kind").string_value();
    if (kind == "init") {
      RETURN_IF_ERROR(LoadInto(F(r, "actor").list_value(), agent->online()->q()));
      RETURN_IF_ERROR(LoadInto(F(r, "actor_param").list_value(), *agent->online()->param_actor()));
      agent->SyncTargets();
    } else if (kind == "step") {
      const std::vector<float> state = Floats(F(r, "state"));
      if (!have_pending) predict(state);  // first step of an episode: acted after the last update
      const std::vector<float> want_x = Floats(F(r, "greedy_params"));
      const std::vector<float> want_q = Floats(F(r, "q"));
      const float* gx = pending_x.data_ptr<float>();
      const float* gq = pending_q.data_ptr<float>();
      int want_best = 0, got_best = 0;
      for (int j = 0; j < p; ++j) worst_x = std::max(worst_x, std::fabs(double(gx[j]) - want_x[j]));
      for (size_t j = 0; j < want_q.size(); ++j) {
        worst_q = std::max(worst_q, std::fabs(double(gq[j]) - want_q[j]));
        if (want_q[j] > want_q[want_best]) want_best = static_cast<int>(j);
        if (gq[j] > gq[got_best]) got_best = static_cast<int>(j);
      }
      ++greedy_compared;
      if (want_best != got_best) {
        if (argmax_differs++ < 5) {
          std::printf("step %lld: greedy action differs (reference %d, ours %d; Q ref %g %g %g)\n",
                      static_cast<long long>(steps), want_best, got_best, want_q[0], want_q[1],
                      want_q[2]);
        }
      }
      Episode e;
      e.observation_size = s;
      e.parameter_size = p;
      e.observations = state;
      const std::vector<float> next = Floats(F(r, "next_state"));
      e.observations.insert(e.observations.end(), next.begin(), next.end());
      e.actions = {static_cast<int32_t>(F(r, "action").number_value())};
      e.params = Floats(F(r, "params"));
      e.rewards = {F(r, "reward").number_value()};
      e.terminal = F(r, "terminal").bool_value();
      RETURN_IF_ERROR(replay.InsertEpisode(e));
      ++steps;
      have_pending = false;
      if (!e.terminal) predict(next);
    } else if (kind == "update") {
      indices.clear();
      const int64_t start = replay.inserted_total() > replay.capacity()
                                ? replay.inserted_total() % replay.capacity()
                                : 0;
      for (const Value& v : F(r, "indices").list_value().values()) {
        indices.push_back((start + static_cast<int64_t>(v.number_value())) % replay.capacity());
      }
      replay.Gather(indices, &batch);
      const learner::UpdateStats st = agent->Update(batch);
      ++updates;
      const auto [q_sum, q_sq] = Sums(agent->online()->q());
      const auto [x_sum, x_sq] = Sums(*agent->online()->param_actor());
      const Struct& wq = F(r, "actor").struct_value();
      const Struct& wx = F(r, "actor_param").struct_value();
      const double d = std::max({std::fabs(q_sum - F(wq, "sum").number_value()),
                                 std::fabs(q_sq - F(wq, "sum_sq").number_value()),
                                 std::fabs(x_sum - F(wx, "sum").number_value()),
                                 std::fabs(x_sq - F(wx, "sum_sq").number_value())});
      worst_sum = std::max(worst_sum, d);
      if (first_sum_divergence < 0 && d > 1e-3) {
        first_sum_divergence = updates;
        std::printf("update %lld: weight sums part by %g (loss ours %g, reference %g)\n",
                    static_cast<long long>(updates), d, st.q_loss, F(r, "loss_q").number_value());
      }
      if (updates % absl::GetFlag(FLAGS_report_every) == 0) {
        std::printf("update %lld (step %lld): worst weight-sum diff %.3g, greedy x %.3g, Q %.3g, "
                    "argmax differs %lld/%lld\n",
                    static_cast<long long>(updates), static_cast<long long>(steps), worst_sum,
                    worst_x, worst_q, static_cast<long long>(argmax_differs),
                    static_cast<long long>(greedy_compared));
      }
      if (absl::GetFlag(FLAGS_max_updates) >= 0 && updates >= absl::GetFlag(FLAGS_max_updates)) break;
    } else if (kind == "weights") {
      std::printf("after update %lld: max |Δw| Q %.3g, parameter actor %.3g\n",
                  static_cast<long long>(F(r, "after_update").number_value()),
                  MaxAbsDiff(F(r, "actor").list_value(), agent->online()->q()),
                  MaxAbsDiff(F(r, "actor_param").list_value(), *agent->online()->param_actor()));
    }
  }
  std::printf("done: %lld steps, %lld updates; worst weight-sum diff %.3g (first > 1e-3 at "
              "update %lld); greedy parameters %.3g, Q %.3g; greedy action differs at %lld of "
              "%lld steps\n",
              static_cast<long long>(steps), static_cast<long long>(updates), worst_sum,
              static_cast<long long>(first_sum_divergence), worst_x, worst_q,
              static_cast<long long>(argmax_differs), static_cast<long long>(greedy_compared));
  return absl::OkStatus();
}

}  // namespace
}  // namespace mpdqn

int main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  mpdqn::InitLogging("warn").IgnoreError();
  absl::Status s = mpdqn::Run();
  if (!s.ok()) {
    std::fprintf(stderr, "mpdqn-trace-replay: %s\n", s.ToString().c_str());
    return 2;
  }
  return 0;
}
