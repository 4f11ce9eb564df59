// The learner's acceptance check for submitted episodes: a SubmitEpisodesRequest from raw bytes,
// each episode converted (EpisodeFromProto) and checked by ValidateEpisode against a domain's
// limits (the first byte picks Platform, Goal or HFO sizes, as the learner's preset would).
// Whatever the check accepts must satisfy everything the replay and the updates rely on;
// anything else aborts (a hole in the validation).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "google/protobuf/stubs/logging.h"

#include "common/episode.h"
#include "common/wire/episode_wire.h"
#include "mpdqn/v1/learner_service.pb.h"

namespace {

void Require(bool ok) {
  if (!ok) std::abort();
}

template <typename T>
void RequireBounded(const std::vector<T>& v) {
  for (T x : v) Require(std::isfinite(x) && std::fabs(static_cast<double>(x)) <= mpdqn::kMaxEpisodeValueMagnitude);
}

}  // namespace

// Protobuf logs every invalid UTF-8 string it parses; the fuzzer would print little else.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  mpdqn::EpisodeLimits limits;
  switch (data[0] % 4) {
    case 0: limits = {9, 3, 0, 3, 200}; break;     // Platform, P-DQN family
    case 1: limits = {17, 4, 0, 3, 100}; break;    // Goal
    case 2: limits = {59, 5, 0, 3, 498}; break;    // HFO
    default: limits = {9, 3, 3, 3, 200}; break;    // Platform, PA-DDPG (scores)
  }
  mpdqn::v1::SubmitEpisodesRequest request;
  if (!request.ParseFromArray(data + 1, static_cast<int>(size - 1))) return 0;
  for (const mpdqn::v1::EpisodeData& d : request.episodes()) {
    const mpdqn::Episode e = mpdqn::EpisodeFromProto(d);
    std::string kind;
    if (!mpdqn::ValidateEpisode(e, limits, &kind).ok()) {
      Require(!kind.empty());
      continue;
    }
    const size_t t = e.actions.size();
    Require(t >= 1 && t <= static_cast<size_t>(limits.max_length));
    Require(e.observation_size == limits.observation_size && e.parameter_size == limits.parameter_size &&
            e.score_size == limits.score_size);
    Require(e.observations.size() == (t + 1) * limits.observation_size);
    Require(e.params.size() == t * limits.parameter_size && e.scores.size() == t * limits.score_size &&
            e.rewards.size() == t);
    for (int32_t a : e.actions) Require(a >= 0 && a < limits.num_actions);
    RequireBounded(e.observations);
    RequireBounded(e.params);
    RequireBounded(e.scores);
    RequireBounded(e.rewards);
    // The Monte-Carlo return the replay computes stays finite (|r| ≤ 1e6, ≤ 498 steps).
    double g = 0.0;
    for (size_t i = t; i-- > 0;) g = e.rewards[i] + 0.99 * g;
    Require(std::isfinite(g));
  }
  return 0;
}
