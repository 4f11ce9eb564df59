// mpdqnctl: status, watch and checkpoint calls against a running learner (or env server).
//   mpdqnctl status --target 127.0.0.1:50061 [--json]
//   mpdqnctl watch --target 127.0.0.1:50061 [--interval_s 2]
//   mpdqnctl checkpoint --target 127.0.0.1:50061
#include <algorithm>
#include <cstdio>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "common/grpc/grpc_util.h"
#include "common/grpc/security_flags.h"
#include "common/status.h"
#include "google/protobuf/util/json_util.h"
#include "mpdqn/v1/actor_service.grpc.pb.h"
#include "mpdqn/v1/env_service.grpc.pb.h"
#include "mpdqn/v1/learner_service.grpc.pb.h"

ABSL_FLAG(std::string, target, "127.0.0.1:50061", "Learner (or env server) host:port.");
ABSL_FLAG(bool, json, false, "Print the raw status as JSON.");
ABSL_FLAG(double, interval_s, 2.0, "Refresh period of `watch`.");
ABSL_FLAG(double, deadline_s, 5.0, "Deadline of each call.");
ABSL_FLAG(int, calls, 1000, "`latency`: number of GetStatus calls.");

namespace mpdqn {
namespace {

std::string Json(const google::protobuf::Message& m) {
  std::string out;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  (void)google::protobuf::util::MessageToJsonString(m, &out, options);
  return out;
}

std::string LearnerTable(const v1::LearnerStatusResponse& s) {
  std::string t = absl::StrFormat(
      "learner  %s on %s, device %s, up %.0f s\n"
      "  updates        %d (%.1f/s)   policy version %d\n"
      "  received       %d episodes (%.1f/s), %d steps (%.0f/s)\n"
      "  replay         %d transitions, %.1f MiB   samples/insert %.2f (target %.2f)\n"
      "  training       return(100) %.4f   P(goal) %.3f   ε %.4f\n"
      "  evaluation     return(100) %.4f   P(goal) %.3f   steps to goal %.2f   (%d episodes)\n"
      "  losses         Q %.6g   actor J %.6g\n"
      "  memory         %.1f MiB resident\n",
      s.algorithm(), s.domain(), s.device(), s.uptime_s(), s.updates(), s.updates_per_second(),
      s.policy_version(), s.episodes_received(), s.episodes_per_second(), s.steps_received(),
      s.steps_per_second(), s.replay_size(), s.replay_bytes() / 1048576.0, s.samples_per_insert(),
      s.samples_per_insert_target(), s.recent_return(), s.recent_p_goal(), s.epsilon(),
      s.eval_return(), s.eval_p_goal(), s.eval_steps_to_goal(), s.eval_episodes(), s.q_loss(),
      s.actor_objective(), s.resident_memory_bytes() / 1048576.0);
  t += absl::StrFormat("  %-20s %10s %12s %10s %12s\n", "actor", "episodes", "steps", "lag",
                       "last seen");
  for (const auto& a : s.actors()) {
    t += absl::StrFormat("  %-20s %10d %12d %10d %10.1f s%s\n", a.actor_id(), a.episodes(),
                         a.steps(), a.policy_lag(), a.last_seen_s_ago(),
                         a.evaluation() ? "  (eval)" : "");
  }
  for (const auto& e : s.errors()) t += absl::StrFormat("  error %-24s %d\n", e.kind(), e.count());
  return t;
}

std::string EnvTable(const v1::EnvStatusResponse& s) {
  std::string t = absl::StrFormat(
      "env server %s, up %.0f s\n  sessions %d active (%d total), %d envs\n"
      "  steps served %d (%.0f/s), episodes %d\n",
      s.address(), s.uptime_s(), s.active_sessions(), s.sessions_total(), s.active_envs(),
      s.steps_served(), s.steps_per_second(), s.episodes_completed());
  for (const auto& e : s.errors()) t += absl::StrFormat("  error %-24s %d\n", e.kind(), e.count());
  return t;
}

std::string ActorTable(const v1::ActorStatusResponse& s) {
  return absl::StrFormat(
      "actor %s%s, up %.0f s, %d envs on %s\n"
      "  accepted       %d episodes, %d steps (%.0f/s)\n"
      "  dropped %d, rejected %d, sessions %d   policy version %d   ε %.4f\n"
      "  recent         return(100) %.4f   P(goal) %.3f\n",
      s.actor_id(), s.evaluation() ? " (eval)" : "", s.uptime_s(), s.num_envs(), s.env_server(),
      s.episodes_submitted(), s.steps_submitted(), s.steps_per_second(), s.episodes_dropped(),
      s.episodes_rejected(), s.sessions_opened(), s.policy_version(), s.epsilon(),
      s.recent_return(), s.recent_p_goal());
}

// Learner status, or env-server / actor status when the target is one of those.
absl::StatusOr<std::string> Status(const ChannelConfig& channel,
                                   const std::shared_ptr<grpc::Channel>& ch, bool json) {
  const absl::Duration deadline = absl::Seconds(absl::GetFlag(FLAGS_deadline_s));
  {
    grpc::ClientContext context;
    PrepareContext(&context, channel, deadline);
    v1::LearnerStatusResponse s;
    grpc::Status st = v1::LearnerService::NewStub(ch)->GetStatus(&context, {}, &s);
    if (st.ok()) return json ? Json(s) : LearnerTable(s);
    if (st.error_code() != grpc::StatusCode::UNIMPLEMENTED) return FromGrpcStatus(st);
  }
  {
    grpc::ClientContext context;
    PrepareContext(&context, channel, deadline);
    v1::EnvStatusResponse s;
    grpc::Status st = v1::EnvService::NewStub(ch)->GetStatus(&context, {}, &s);
    if (st.ok()) return json ? Json(s) : EnvTable(s);
    if (st.error_code() != grpc::StatusCode::UNIMPLEMENTED) return FromGrpcStatus(st);
  }
  grpc::ClientContext context;
  PrepareContext(&context, channel, deadline);
  v1::ActorStatusResponse s;
  MPDQN_RETURN_IF_ERROR(FromGrpcStatus(v1::ActorService::NewStub(ch)->GetStatus(&context, {}, &s)));
  return json ? Json(s) : ActorTable(s);
}

int Main(const std::string& command) {
  auto configured = ChannelFromFlags(absl::GetFlag(FLAGS_target));
  if (!configured.ok()) {
    std::fprintf(stderr, "mpdqnctl: %s\n", configured.status().ToString().c_str());
    return 2;
  }
  const ChannelConfig channel = *configured;
  auto ch = MakeChannel(channel);
  if (!ch.ok()) {
    std::fprintf(stderr, "mpdqnctl: %s\n", ch.status().ToString().c_str());
    return 2;
  }
  if (command == "status" || command == "watch") {
    while (true) {
      auto text = Status(channel, *ch, absl::GetFlag(FLAGS_json));
      if (command == "watch") std::printf("\033[H\033[2J");  // clear, cursor home
      if (!text.ok()) {
        std::fprintf(stderr, "mpdqnctl: %s: %s\n", channel.target.c_str(),
                     text.status().ToString().c_str());
        if (command == "status") return 1;
      } else {
        std::printf("%s", text->c_str());
        if (command == "watch") std::printf("\n(refreshing every %.1f s; Ctrl-C to stop)\n",
                                            absl::GetFlag(FLAGS_interval_s));
      }
      std::fflush(stdout);
      if (command == "status") return 0;
      absl::SleepFor(absl::Seconds(absl::GetFlag(FLAGS_interval_s)));
    }
  }
  if (command == "latency") {
    // GetStatus round-trip latency over one channel: p50, p99, max.
    std::vector<double> ms;
    auto stub = v1::LearnerService::NewStub(*ch);
    for (int i = 0; i < absl::GetFlag(FLAGS_calls); ++i) {
      grpc::ClientContext context;
      PrepareContext(&context, channel, absl::Seconds(absl::GetFlag(FLAGS_deadline_s)));
      v1::LearnerStatusResponse s;
      const absl::Time t0 = absl::Now();
      grpc::Status st = stub->GetStatus(&context, {}, &s);
      if (!st.ok()) {
        std::fprintf(stderr, "mpdqnctl: %s\n", st.error_message().c_str());
        return 1;
      }
      ms.push_back(absl::ToDoubleMilliseconds(absl::Now() - t0));
      absl::SleepFor(absl::Milliseconds(10));
    }
    std::sort(ms.begin(), ms.end());
    auto at = [&](double q) { return ms[std::min(ms.size() - 1, static_cast<size_t>(q * ms.size()))]; };
    std::printf("GetStatus latency over %zu calls: p50 %.2f ms, p99 %.2f ms, max %.2f ms\n",
                ms.size(), at(0.5), at(0.99), ms.back());
    return 0;
  }
  if (command == "checkpoint") {
    grpc::ClientContext context;
    PrepareContext(&context, channel, absl::Seconds(60));
    v1::CheckpointResponse r;
    grpc::Status st = v1::LearnerService::NewStub(*ch)->Checkpoint(&context, {}, &r);
    if (!st.ok()) {
      std::fprintf(stderr, "mpdqnctl: checkpoint: %s\n", st.error_message().c_str());
      return 1;
    }
    std::printf("checkpoint %s at %lld updates\n", r.path().c_str(),
                static_cast<long long>(r.updates()));
    return 0;
  }
  std::fprintf(stderr, "mpdqnctl: unknown command '%s' (status, watch, checkpoint, latency)\n",
               command.c_str());
  return 2;
}

}  // namespace
}  // namespace mpdqn

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "mpdqnctl status|watch|checkpoint|latency --target host:port [--json] [--auth_token[_file] T] [--tls_ca CA [--tls_cert C --tls_key K]]");
  std::vector<char*> rest = absl::ParseCommandLine(argc, argv);
  if (rest.size() != 2) {
    std::fprintf(stderr, "usage: mpdqnctl status|watch|checkpoint --target host:port\n");
    return 2;
  }
  return mpdqn::Main(rest[1]);
}
