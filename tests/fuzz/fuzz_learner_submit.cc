// The learner's submission path as a third-party client reaches it, without gRPC: raw bytes →
// SubmitEpisodesRequest → Learner::Submit (the size and actor checks, every episode against
// the learner's own domain, the duplicate check, an all-or-none insert into the replay) →
// a few of the updates the accepted transitions owe, over whatever the replay holds. The first
// byte picks the algorithm (MP-DQN with mixed n-step targets, P-DQN, SP-DQN, PA-DDPG) of a small
// Platform learner. Nothing may crash; what Submit accepts must be counted exactly, and every
// update's losses must stay finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>

#include "google/protobuf/stubs/logging.h"

#include "common/nets/runtime.h"
#include "common/wire/episode_wire.h"
#include "learner/service/learner.h"
#include "learner/training/preset.h"
#include "spdlog/spdlog.h"

namespace {

void Require(bool ok) {
  if (!ok) std::abort();
}

std::unique_ptr<mpdqn::learner::Learner> MakeLearner(int algorithm) {
  static const char* kAlgorithms[] = {"mpdqn", "pdqn", "spdqn", "paddpg"};
  mpdqn::OptionMap options = {{"domain", "platform"},
                              {"algorithm", kAlgorithms[algorithm]},
                              {"batch_size", "4"},
                              {"initial_memory_threshold", "4"},
                              {"replay_capacity", "256"},
                              {"q_hidden", "16"},
                              {"actor_hidden", "16"},
                              {"beta", algorithm == 0 ? "0.25" : "0"},
                              {"seed", "1"}};
  mpdqn::v1::DomainSpec spec;
  spec.set_id("platform-v1");
  spec.set_observation_size(9);
  spec.set_parameter_size(3);
  spec.set_max_episode_steps(200);
  for (int a = 0; a < 3; ++a) {
    mpdqn::v1::ParameterSpec* p = spec.add_actions()->add_parameters();
    p->set_low(-1);
    p->set_high(1);
  }
  auto preset = mpdqn::learner::PresetFrom(options, spec);
  if (!preset.ok()) {
    std::fprintf(stderr, "fuzz_learner_submit: %s\n", preset.status().ToString().c_str());
    std::abort();
  }
  mpdqn::learner::LearnerConfig config;
  config.core = preset->core;
  config.core.max_update_backlog = 0;
  config.epsilon = preset->exploration.epsilon;
  config.domain = "platform";
  auto learner = std::make_unique<mpdqn::learner::Learner>(config, torch::kCPU);
  Require(learner->StartFresh().ok());
  return learner;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  spdlog::set_level(spdlog::level::off);
  mpdqn::nets::ConfigureTorchRuntime(1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  mpdqn::v1::SubmitEpisodesRequest request;
  if (!request.ParseFromArray(data + 1, static_cast<int>(size - 1))) return 0;
  // A fresh learner per input keeps runs reproducible (its seed is fixed).
  torch::manual_seed(1);
  auto learner = MakeLearner(data[0] % 4);
  const uint64_t before = learner->global_episodes();
  const std::string actor = request.actor_id().empty() ? "peer" : request.actor_id();
  const absl::Status s = learner->Submit(actor, request, absl::ZeroDuration());
  // Whole episodes and last pieces complete an episode; other pieces only add steps.
  uint64_t ended = 0;
  for (const auto& e : request.episodes()) ended += mpdqn::EndsEpisode(e);
  if (s.ok()) {
    Require(request.evaluation() || learner->global_episodes() == before + ended);
    // Again with the same (stream, sequence): a resend, acknowledged but not stored again.
    if (request.stream_id() != 0 && !request.evaluation()) {
      Require(learner->Submit(actor, request, absl::ZeroDuration()).ok());
      Require(learner->global_episodes() == before + ended);
    }
    // The next request of the stream repeats the pieces: a piece that continues an episode
    // must now follow it, so it is refused unless its episode ended; nothing is half stored.
    if (request.stream_id() != 0 && !request.evaluation()) {
      mpdqn::v1::SubmitEpisodesRequest next = request;
      next.set_sequence(request.sequence() + 1);
      const uint64_t at = learner->global_episodes();
      const absl::Status n = learner->Submit(actor, next, absl::ZeroDuration());
      Require(n.ok() ? learner->global_episodes() == at + ended : learner->global_episodes() == at);
    }
  } else {
    Require(learner->global_episodes() == before);
    Require(!s.message().empty());
  }
  learner->RunOwedUpdates(3);
  const auto [q_loss, actor_objective] = learner->last_losses();
  Require(std::isfinite(q_loss) && std::isfinite(actor_objective));
  return 0;
}
