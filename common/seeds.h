// Every seed the system derives from a seed it was given, in one place. Changing any of these
// changes every result (and the determinism figures in docs/results.md), so they are named
// here and nowhere else.
//
// mpdqn-train (seed s, the preset's `seed`):
//   training environment i ............ s + i                 (VectorEnvSeed)
//   exploration (ε-greedy, noise) ..... s + 17                (TrainerExploration)
//   evaluation environment i .......... s + 1000003 + i       (TrainerEvaluation, VectorEnvSeed)
//   agent: torch::manual_seed(s), its std::mt19937_64(s); replay sampling: ReplaySampling(s)
//   Q-PAMDP: its two NumPy-style streams are seeded from TrainerExploration(s) (discrete
//   actions: key {seed, 0, 1}; parameter draws: {seed, 0, 2}); evaluation as above
// mpdqn-actor (seed a, --seed), session n = 0, 1, ... (a new session after each reconnect):
//   environment i ..................... a + n · 100003 + i    (ActorSession, VectorEnvSeed)
//   exploration ....................... a + n + 1             (ActorExploration)
// mpdqn-learner: the preset's seed s, as the agent and replay above.
#pragma once

#include <cstdint>

namespace mpdqn::seeds {

inline constexpr uint64_t kSessionStride = 100003;

inline uint64_t VectorEnvSeed(uint64_t base, int env) { return base + static_cast<uint64_t>(env); }
inline uint64_t TrainerExploration(uint64_t seed) { return seed + 17; }
inline uint64_t TrainerEvaluation(uint64_t seed) { return seed + 1000003; }
inline uint64_t ReplaySampling(uint64_t seed) { return seed ^ 0x9e3779b97f4a7c15ULL; }
inline uint64_t ActorSession(uint64_t seed, int64_t session) {
  return seed + static_cast<uint64_t>(session) * kSessionStride;
}
inline uint64_t ActorExploration(uint64_t seed, int64_t session) {
  return seed + static_cast<uint64_t>(session) + 1;
}

}  // namespace mpdqn::seeds
