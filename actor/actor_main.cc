// mpdqn-actor: steps environments of one or more mpdqn-env-servers with a CPU copy of the
// learner's policy, explores as the paper does, and streams whole episodes to the learner.
// Newest weights are applied between steps as they arrive. When the learner or an env
// server goes away it reconnects with exponential backoff and jitter; the episodes in flight
// in a lost environment session are dropped (and counted), nothing acknowledged is lost.
//   mpdqn-actor --config deploy/configs/platform_mpdqn.conf --learner 127.0.0.1:50061 \
//       --env_servers 127.0.0.1:50051 --num_envs 8 --seed 11 [--eval]
#include <atomic>
#include <deque>
#include <fstream>
#include <random>
#include <thread>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/match.h"
#include "absl/strings/str_split.h"
#include "absl/synchronization/mutex.h"
#include "actor/exploration.h"
#include "actor/policy_actor.h"
#include "actor/remote_environment.h"
#include "common/config_file.h"
#include "common/episode_window.h"
#include "common/grpc/grpc_util.h"
#include "common/logging.h"
#include "common/nets/runtime.h"
#include "common/signals.h"
#include "common/status.h"
#include "common/wire/episode_wire.h"
#include "common/rate_meter.h"
#include "mpdqn/v1/actor_service.grpc.pb.h"
#include "mpdqn/v1/learner_service.grpc.pb.h"
#include "spdlog/spdlog.h"

ABSL_FLAG(std::string, config, "", "Preset file (the learner's): domain and exploration keys.");
ABSL_FLAG(std::string, set, "", "Overrides, 'key=value,key=value'.");
ABSL_FLAG(std::string, learner, "127.0.0.1:50061", "Learner address host:port.");
ABSL_FLAG(std::string, env_servers, "127.0.0.1:50051", "Env servers, comma-separated.");
ABSL_FLAG(int, num_envs, 8, "Environments in this actor's session.");
ABSL_FLAG(uint64_t, seed, 1, "Seed of the environments (env i: seed + i) and of exploration.");
ABSL_FLAG(std::string, actor_id, "", "Name in the learner's status (default: host:pid).");
ABSL_FLAG(bool, eval, false, "Evaluation actor: greedy, no exploration, episodes only scored.");
ABSL_FLAG(std::string, auth_token, "", "Bearer token for the learner and env servers.");
ABSL_FLAG(std::string, auth_token_file, "", "File holding the bearer token.");
ABSL_FLAG(int, eval_round, 100, "Evaluation actor: episodes per round (then --eval_pause_s).");
ABSL_FLAG(double, eval_pause_s, 5.0, "Evaluation actor: pause between rounds (spares the CPU).");
ABSL_FLAG(int64_t, max_episodes, 0, "Stop after this many episodes (0 = run until signalled).");
ABSL_FLAG(std::string, summary_file, "", "On exit, write a JSON summary (episodes, steps, ...).");
ABSL_FLAG(int, status_port, -1, "Serve ActorService.GetStatus on this loopback port (0 = any, -1 = off).");
ABSL_FLAG(std::string, status_port_file, "", "Write the status port here once serving.");
ABSL_FLAG(int, submit_window, 4,
          "Requests written to the learner before waiting for their acknowledgements (each "
          "request carries the episodes that ended in one vector step).");
ABSL_FLAG(std::string, log_level, "info", "trace, debug, info, warn, error.");

namespace mpdqn {
namespace {

std::atomic<bool> g_stop{false};

// Exponential backoff with jitter: 100 ms, 200 ms, ... up to 5 s.
class Backoff {
 public:
  explicit Backoff(uint64_t seed) : rng_(seed) {}
  void Wait() {
    const double base = std::min(5.0, 0.1 * (1 << std::min(attempt_++, 6)));
    const double s = base * std::uniform_real_distribution<double>(0.5, 1.0)(rng_);
    for (double t = 0; t < s && !g_stop; t += 0.05) absl::SleepFor(absl::Milliseconds(50));
  }
  void Reset() { attempt_ = 0; }

 private:
  int attempt_ = 0;
  std::mt19937_64 rng_;
};

// The newest policy the learner pushed, filled by the watcher thread.
struct LatestPolicy {
  absl::Mutex mu;
  uint64_t version ABSL_GUARDED_BY(mu) = 0;
  bool has_weights ABSL_GUARDED_BY(mu) = false;
  v1::NetworkArchitecture architecture ABSL_GUARDED_BY(mu);
  std::vector<nets::NamedTensor> tensors ABSL_GUARDED_BY(mu);
  double epsilon ABSL_GUARDED_BY(mu) = 1.0;
};

void WatchPolicy(const ChannelConfig& channel, LatestPolicy* latest, const std::string& actor_id) {
  Backoff backoff(std::random_device{}());
  while (!g_stop) {
    auto ch = MakeChannel(channel);
    if (!ch.ok()) return;
    auto stub = v1::LearnerService::NewStub(*ch);
    grpc::ClientContext context;
    PrepareContext(&context, channel, absl::InfiniteDuration());
    v1::WatchPolicyRequest request;
    request.set_actor_id(actor_id);
    auto reader = stub->WatchPolicy(&context, request);
    v1::PolicyUpdate update;
    while (!g_stop && reader->Read(&update)) {
      backoff.Reset();
      absl::MutexLock lock(&latest->mu);
      latest->epsilon = update.epsilon();
      if (update.tensors_size() > 0) {
        latest->version = update.version();
        latest->architecture = update.architecture();
        latest->tensors.clear();
        for (const v1::Tensor& t : update.tensors()) {
          latest->tensors.push_back({t.name(), {t.shape().begin(), t.shape().end()},
                                     {t.data().begin(), t.data().end()}});
        }
        latest->has_weights = true;
      }
    }
    if (g_stop) context.TryCancel();
    grpc::Status s = reader->Finish();
    if (!g_stop) {
      spdlog::warn("policy stream from {} ended ({}); reconnecting", channel.target, s.error_message());
      backoff.Wait();
    }
  }
}

absl::StatusOr<nets::NetworkConfig> NetworksFrom(const v1::NetworkArchitecture& a) {
  nets::NetworkConfig c;
  ASSIGN_OR_RETURN(c.algorithm, nets::ParseAlgorithm(a.algorithm()));
  c.state_size = a.state_size();
  c.param_sizes.assign(a.param_sizes().begin(), a.param_sizes().end());
  c.q_hidden.assign(a.q_hidden().begin(), a.q_hidden().end());
  c.actor_hidden.assign(a.actor_hidden().begin(), a.actor_hidden().end());
  ASSIGN_OR_RETURN(c.q_activation, nets::ParseActivation(a.q_activation()));
  ASSIGN_OR_RETURN(c.actor_activation, nets::ParseActivation(a.actor_activation()));
  RETURN_IF_ERROR(c.Validate());
  return c;
}

// The episode stream to the learner, pipelined: up to `window` episodes are written without
// waiting for their acknowledgements (a reader thread collects them), so the actor keeps
// stepping while the learner inserts. Unacknowledged episodes are kept and written again, in
// order and with their sequence numbers, after a reconnect; the learner drops any it already
// accepted (same stream id and sequence), so every episode is stored exactly once. The window
// carries the learner's back-pressure: when it is full, Submit waits.
class EpisodeSink {
 public:
  EpisodeSink(ChannelConfig channel, std::string actor_id, bool eval, size_t window)
      : channel_(std::move(channel)), actor_id_(std::move(actor_id)), eval_(eval),
        window_(std::max<size_t>(1, window)), backoff_(std::random_device{}()),
        stream_id_(std::random_device{}() | (uint64_t{std::random_device{}()} << 32) | 1) {}
  ~EpisodeSink() { Reset(); }

  // Adds one finished episode of `steps` steps to the request being built.
  void Add(const v1::EpisodeData& episode, int64_t steps) {
    *batch_.request.add_episodes() = episode;
    batch_.steps += steps;
  }
  // Queues the request built so far (if it holds any episode) and writes it, waiting while
  // `window` requests are unacknowledged. Returns false only when stopping.
  bool Send() {
    if (batch_.request.episodes().empty()) return true;
    Pending p = std::move(batch_);
    batch_ = Pending();
    p.request.set_actor_id(actor_id_);
    p.request.set_evaluation(eval_);
    p.request.set_stream_id(stream_id_);
    {
      absl::MutexLock lock(&mu_);
      p.request.set_sequence(++sequence_);
      pending_.push_back(std::move(p));
    }
    return Drain(window_ - 1, absl::InfiniteFuture(), true);
  }
  // Waits until every queued request is acknowledged (also after a stop signal); false at
  // `deadline`.
  bool Flush(absl::Time deadline) { return Drain(0, deadline, false); }
  // Episodes written (or queued) but not acknowledged.
  size_t unacknowledged() {
    absl::MutexLock lock(&mu_);
    size_t n = 0;
    for (const Pending& p : pending_) n += p.request.episodes_size();
    return n;
  }

  uint64_t rejected() {
    absl::MutexLock lock(&mu_);
    return rejected_;
  }
  // Episodes and steps the learner accepted.
  std::pair<int64_t, int64_t> accepted() {
    absl::MutexLock lock(&mu_);
    return {accepted_episodes_, accepted_steps_};
  }

 private:
  struct Pending {
    v1::SubmitEpisodesRequest request;
    int64_t steps = 0;
  };

  // Writes what is queued and waits until at most `max_pending` requests are unacknowledged,
  // reconnecting (and rewriting the unacknowledged ones) whenever the stream breaks.
  bool Drain(size_t max_pending, absl::Time deadline, bool stop_on_signal) {
    while (!(stop_on_signal && g_stop)) {
      if (!stream_ && !Connect()) {
        if (absl::Now() > deadline) return false;
        backoff_.Wait();
        continue;
      }
      if (!WriteQueued()) {
        spdlog::warn("episode stream to {} broke; reconnecting", channel_.target);
        Reset();
        if (absl::Now() > deadline) return false;
        backoff_.Wait();
        continue;
      }
      absl::MutexLock lock(&mu_);
      auto ready = [&]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
        return pending_.size() <= max_pending || broken_ || written_ < pending_.size();
      };
      mu_.AwaitWithTimeout(absl::Condition(&ready), absl::Milliseconds(200));
      if (pending_.size() <= max_pending) {
        backoff_.Reset();
        return true;
      }
      if (absl::Now() > deadline) return false;
    }
    return false;
  }

  // Writes every queued request this stream has not carried yet; false if the stream broke.
  bool WriteQueued() {
    while (true) {
      v1::SubmitEpisodesRequest request;
      {
        absl::MutexLock lock(&mu_);
        if (broken_) return false;
        if (written_ >= pending_.size()) return true;
        request = pending_[written_].request;
        ++written_;
      }
      if (!stream_->Write(request)) return false;
    }
  }

  void ReadAcks(grpc::ClientReaderWriter<v1::SubmitEpisodesRequest,
                                         v1::SubmitEpisodesResponse>* stream) {
    v1::SubmitEpisodesResponse response;
    while (stream->Read(&response)) {
      absl::MutexLock lock(&mu_);
      // Acknowledgements come in the order the requests were written.
      while (!pending_.empty() && pending_.front().request.sequence() <= response.sequence()) {
        Pending p = std::move(pending_.front());
        pending_.pop_front();
        --written_;
        if (p.request.sequence() != response.sequence()) continue;
        if (response.accepted()) {
          accepted_episodes_ += p.request.episodes_size();
          accepted_steps_ += p.steps;
        } else if (response.error().code() ==
                   static_cast<int>(absl::StatusCode::kDeadlineExceeded)) {
          // Back-pressure timeout: queue it again (a new sequence number, at the end).
          p.request.set_sequence(++sequence_);
          pending_.push_back(std::move(p));
        } else {
          rejected_ += p.request.episodes_size();
          spdlog::warn("learner rejected {} episodes: {}", p.request.episodes_size(),
                       response.error().message());
        }
      }
    }
    absl::MutexLock lock(&mu_);
    broken_ = true;
  }

  bool Connect() {
    auto ch = MakeChannel(channel_);
    if (!ch.ok()) return false;
    stub_ = v1::LearnerService::NewStub(*ch);
    context_ = std::make_unique<grpc::ClientContext>();
    PrepareContext(context_.get(), channel_, absl::InfiniteDuration());
    stream_ = stub_->SubmitEpisodes(context_.get());
    if (!stream_) return false;
    {
      absl::MutexLock lock(&mu_);
      broken_ = false;
      written_ = 0;  // a new stream carries every unacknowledged episode again
    }
    reader_ = std::thread(&EpisodeSink::ReadAcks, this, stream_.get());
    return true;
  }
  void Reset() {
    if (stream_) {
      context_->TryCancel();
      if (reader_.joinable()) reader_.join();
      stream_->Finish().ok();
    }
    stream_.reset();
    context_.reset();
  }

  ChannelConfig channel_;
  std::string actor_id_;
  bool eval_;
  const size_t window_;
  Backoff backoff_;
  const uint64_t stream_id_;
  std::unique_ptr<v1::LearnerService::Stub> stub_;
  std::unique_ptr<grpc::ClientContext> context_;
  std::unique_ptr<grpc::ClientReaderWriter<v1::SubmitEpisodesRequest, v1::SubmitEpisodesResponse>>
      stream_;
  std::thread reader_;
  Pending batch_;  // the request being built (the caller's thread only)
  absl::Mutex mu_;
  uint64_t sequence_ ABSL_GUARDED_BY(mu_) = 0;
  std::deque<Pending> pending_ ABSL_GUARDED_BY(mu_);
  size_t written_ ABSL_GUARDED_BY(mu_) = 0;
  bool broken_ ABSL_GUARDED_BY(mu_) = false;
  uint64_t rejected_ ABSL_GUARDED_BY(mu_) = 0;
  int64_t accepted_episodes_ ABSL_GUARDED_BY(mu_) = 0, accepted_steps_ ABSL_GUARDED_BY(mu_) = 0;
};

// Figures this actor reports through ActorService.GetStatus.
struct ActorFigures {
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
                         v1::ActorStatusResponse* out) override {
    if (grpc::Status s = CheckAuth(*context, token_); !s.ok()) return s;
    absl::MutexLock lock(&figures_->mu);
    *out = figures_->status;
    out->set_uptime_s(absl::ToDoubleSeconds(absl::Now() - figures_->start));
    out->set_steps_per_second(figures_->steps.PerSecond());
    if (!figures_->recent.empty()) {
      out->set_recent_return(figures_->recent.mean_return());
      out->set_recent_p_goal(figures_->recent.p_goal());
    }
    return grpc::Status::OK;
  }

 private:
  ActorFigures* figures_;
  const std::string token_;
};

absl::Status Run() {
  OptionMap options;
  if (!absl::GetFlag(FLAGS_config).empty()) {
    ASSIGN_OR_RETURN(options, LoadConfigFile(absl::GetFlag(FLAGS_config)));
  }
  RETURN_IF_ERROR(ApplyOverrides(absl::GetFlag(FLAGS_set), &options));
  // The actor reads only the domain and exploration keys; the rest is the learner's.
  OptionReader r(options);
  ASSIGN_OR_RETURN(std::string domain, r.String("domain", "platform"));
  ASSIGN_OR_RETURN(actor::ExplorationConfig exploration, actor::ExplorationConfigFrom(r));
  std::string token = absl::GetFlag(FLAGS_auth_token);
  if (!absl::GetFlag(FLAGS_auth_token_file).empty()) {
    ASSIGN_OR_RETURN(token, ReadTokenFile(absl::GetFlag(FLAGS_auth_token_file)));
  }
  const bool eval = absl::GetFlag(FLAGS_eval);
  std::string actor_id = absl::GetFlag(FLAGS_actor_id);
  if (actor_id.empty()) actor_id = (eval ? "eval-" : "actor-") + std::to_string(getpid());
  const std::vector<std::string> env_servers =
      absl::StrSplit(absl::GetFlag(FLAGS_env_servers), ',', absl::SkipWhitespace());
  if (env_servers.empty()) return absl::InvalidArgumentError("--env_servers is empty");

  nets::ConfigureTorchRuntime(1);
  ActorFigures figures;
  {
    absl::MutexLock lock(&figures.mu);
    figures.status.set_actor_id(actor_id);
    figures.status.set_evaluation(eval);
    figures.status.set_num_envs(absl::GetFlag(FLAGS_num_envs));
  }
  ActorStatusService status_service(&figures, token);
  std::unique_ptr<grpc::Server> status_server;
  if (absl::GetFlag(FLAGS_status_port) >= 0) {
    ServerConfig sc;
    sc.port = absl::GetFlag(FLAGS_status_port);
    sc.auth_token = token;
    ASSIGN_OR_RETURN(StartedServer started, StartServer(sc, {&status_service}));
    status_server = std::move(started.server);
    WritePortFile(absl::GetFlag(FLAGS_status_port_file), started.port);
  }
  ChannelConfig learner_channel{absl::GetFlag(FLAGS_learner), token};
  LatestPolicy latest;
  std::thread watcher(WatchPolicy, learner_channel, &latest, actor_id);
  EpisodeSink sink(learner_channel, actor_id, eval, absl::GetFlag(FLAGS_submit_window));

  // Wait for the first policy.
  v1::NetworkArchitecture architecture;
  {
    absl::MutexLock lock(&latest.mu);
    while (!latest.has_weights && !g_stop) {
      latest.mu.AwaitWithTimeout(absl::Condition(&latest.has_weights), absl::Seconds(5));
      if (!latest.has_weights) spdlog::info("waiting for a policy from {}", learner_channel.target);
    }
    architecture = latest.architecture;
  }
  if (g_stop) {
    watcher.join();
    return absl::OkStatus();
  }
  ASSIGN_OR_RETURN(nets::NetworkConfig networks, NetworksFrom(architecture));
  nets::PolicyNetworks policy(networks);
  uint64_t applied_version = ~0ull;
  auto apply_newest = [&]() -> double {
    absl::MutexLock lock(&latest.mu);
    if (latest.version != applied_version) {
      absl::Status s = nets::ImportParameters(latest.tensors, policy->ActingModules());
      if (!s.ok()) spdlog::error("cannot apply policy {}: {}", latest.version, s.ToString());
      applied_version = latest.version;
    }
    return latest.epsilon;
  };
  apply_newest();

  const uint64_t seed = absl::GetFlag(FLAGS_seed);
  const int num_envs = absl::GetFlag(FLAGS_num_envs);
  const int64_t max_episodes = absl::GetFlag(FLAGS_max_episodes);
  int64_t episodes = 0, steps = 0, dropped = 0, sessions = 0, goals = 0;
  double return_sum = 0.0;
  Backoff backoff(seed);
  while (!g_stop && (max_episodes == 0 || episodes < max_episodes)) {
    const std::string target = env_servers[sessions % env_servers.size()];
    v1::OpenSessionRequest open;
    open.set_domain(domain);
    open.set_num_envs(num_envs);
    // A reconnected session gets fresh seeds, never a replay of the previous trajectories.
    open.set_seed(seed + static_cast<uint64_t>(sessions) * 100003ull);
    for (const auto& [k, v] : options) {
      if (absl::StartsWith(k, "domain.")) (*open.mutable_options())[k.substr(7)] = v;
    }
    ++sessions;
    auto env = actor::RemoteEnvironment::Open(ChannelConfig{target, token}, open, absl::Seconds(2));
    if (!env.ok()) {
      spdlog::warn("env server {}: {}; retrying", target, env.status().ToString());
      backoff.Wait();
      continue;
    }
    backoff.Reset();
    spdlog::info("{}: session with {} envs on {} ({})", actor_id, num_envs, target,
                 (*env)->spec().id());
    {
      absl::MutexLock lock(&figures.mu);
      figures.status.set_sessions_opened(sessions);
      figures.status.set_env_server(target);
    }
    if (absl::Status s = actor::PolicyActor::CheckCompatible(policy, (*env)->opened()); !s.ok()) {
      spdlog::error("env server {}: {}; retrying", target, s.ToString());
      backoff.Wait();
      continue;
    }
    actor::PolicyActor acting(policy, (*env)->opened(), exploration, seed + sessions);
    // An evaluation with a fixed number of episodes takes environment i's first m_i episodes
    // (Σ m_i = max_episodes), so short episodes are not over-counted.
    std::vector<int64_t> quota(num_envs, -1);
    if (eval && max_episodes > 0) {
      for (int i = 0; i < num_envs; ++i) {
        quota[i] = (max_episodes - episodes) / num_envs + (i < (max_episodes - episodes) % num_envs);
      }
    }
    v1::StepRequest request;
    v1::StepResponse response;
    std::vector<Episode> finished;
    std::vector<std::pair<int, actor::EpisodeSummary>> summaries;
    v1::EpisodeData data;
    while (!g_stop && (max_episodes == 0 || episodes < max_episodes)) {
      const double epsilon = apply_newest();
      acting.Act(eval ? -1.0 : epsilon, &request);
      if (absl::Status s = (*env)->Step(request, &response); !s.ok()) {
        dropped += num_envs;
        {
          absl::MutexLock lock(&figures.mu);
          figures.status.set_episodes_dropped(dropped);
        }
        spdlog::warn("env server {} failed ({}); {} episodes in flight dropped ({} so far)", target,
                     s.ToString(), num_envs, dropped);
        break;
      }
      finished.clear();
      summaries.clear();
      if (absl::Status s = acting.Observe(response, &finished, &summaries); !s.ok()) {
        dropped += num_envs;
        spdlog::warn("env server {} sent a malformed step ({}); session dropped", target,
                     s.ToString());
        break;
      }
      for (size_t i = 0; i < finished.size(); ++i) {
        if (max_episodes > 0 && episodes >= max_episodes) break;  // exactly max_episodes
        int64_t& left = quota[summaries[i].first];
        if (left == 0) continue;
        if (left > 0) --left;
        data.Clear();
        EpisodeToProto(finished[i], &data);
        data.set_goal_scored(summaries[i].second.goal);
        data.set_policy_version(applied_version);
        sink.Add(data, finished[i].length());
        ++episodes;
        steps += finished[i].length();
        return_sum += summaries[i].second.episode_return;
        goals += summaries[i].second.goal;
        figures.steps.Add(finished[i].length());
        {
          absl::MutexLock lock(&figures.mu);
          const auto [accepted_episodes, accepted_steps] = sink.accepted();
          figures.status.set_episodes_submitted(accepted_episodes);
          figures.status.set_steps_submitted(accepted_steps);
          figures.status.set_episodes_rejected(sink.rejected());
          figures.status.set_policy_version(applied_version);
          figures.status.set_epsilon(eval ? 0.0 : epsilon);
          figures.recent.Add(summaries[i].second.episode_return, summaries[i].second.goal,
                             summaries[i].second.length);
        }
        if (eval && episodes % absl::GetFlag(FLAGS_eval_round) == 0) {
          if (!sink.Send()) break;
          for (double t = 0; t < absl::GetFlag(FLAGS_eval_pause_s) && !g_stop; t += 0.1) {
            absl::SleepFor(absl::Milliseconds(100));
          }
        }
      }
      // The episodes that ended in this vector step travel in one request.
      if (!sink.Send()) break;
    }
  }
  sink.Send();  // anything built before a stop or a broken session
  // Wait for the acknowledgements of what is written (briefly after a stop signal).
  if (!sink.Flush(absl::Now() + (g_stop ? absl::Seconds(5) : absl::Seconds(120)))) {
    spdlog::warn("{}: {} episodes were written but not acknowledged by the learner", actor_id,
                 sink.unacknowledged());
  }
  const auto [accepted_episodes, accepted_steps] = sink.accepted();
  spdlog::info("{}: {} episodes ({} steps) accepted by the learner, {} in-flight episodes "
               "dropped, {} rejected, {} sessions", actor_id, accepted_episodes, accepted_steps,
               dropped, sink.rejected(), sessions);
  if (!absl::GetFlag(FLAGS_summary_file).empty()) {
    std::ofstream(absl::GetFlag(FLAGS_summary_file))
        << "{\"actor_id\":\"" << actor_id << "\",\"episodes\":" << accepted_episodes
        << ",\"steps\":" << accepted_steps << ",\"unacknowledged\":" << sink.unacknowledged()
        << ",\"dropped\":" << dropped << ",\"rejected\":" << sink.rejected()
        << ",\"sessions\":" << sessions
        << ",\"mean_return\":" << (episodes ? return_sum / episodes : 0.0)
        << ",\"p_goal\":" << (episodes ? static_cast<double>(goals) / episodes : 0.0) << "}\n";
  }
  g_stop = true;
  watcher.join();
  if (status_server) status_server->Shutdown(std::chrono::system_clock::now());
  return absl::OkStatus();
}

}  // namespace
}  // namespace mpdqn

int main(int argc, char** argv) {
  mpdqn::InstallTerminationHandler();
  absl::SetProgramUsageMessage("An actor process.\n  mpdqn-actor --config ... --learner host:port --env_servers host:port");
  absl::ParseCommandLine(argc, argv);
  if (auto s = mpdqn::InitLogging(absl::GetFlag(FLAGS_log_level)); !s.ok()) return 2;
  std::thread signals([] {
    mpdqn::WaitForTerminationSignal();
    mpdqn::g_stop = true;
  });
  signals.detach();
  absl::Status s = mpdqn::Run();
  if (!s.ok()) {
    spdlog::critical("mpdqn-actor: {}", s.ToString());
    return 2;
  }
  return 0;
}
