// EpisodePieces: the partial-episode bookkeeping of an actor's stream (EpisodeSink), per
// environment: the key of its episode in progress (unique within the stream) and how many of
// its transitions were sent. With piece_steps > 0 an episode goes to the learner in pieces of
// at least that many transitions as it is played and its last piece when it ends; with 0, whole
// when it ends. An episode past the quota, or in progress when its session ends, is abandoned:
// the learner forgets its pieces.
#pragma once

#include <cstdint>
#include <vector>

#include "actor/episode_sink.h"
#include "actor/policy_actor.h"

namespace mpdqn::actor {

class EpisodePieces {
 public:
  // `sink` is used, not owned.
  EpisodePieces(int num_envs, int piece_steps, EpisodeSink* sink)
      : piece_steps_(piece_steps), sink_(sink), key_(num_envs, 0), sent_(num_envs, 0) {}

  // A new session: the episodes in progress get no further piece; fresh keys for the next.
  void AbandonOpen();
  // The episode of environment f.env ended: adds it (whole, or its last piece) to the request
  // being built; one past the quota is abandoned instead. True if it was added.
  bool Finish(const FinishedEpisode& f);
  // Adds a piece of each episode in progress that has piece_steps unsent transitions.
  void AddPieces(const PolicyActor& acting, uint64_t policy_version);

 private:
  const int piece_steps_;
  EpisodeSink* const sink_;
  std::vector<uint64_t> key_;
  std::vector<int64_t> sent_;
  uint64_t last_key_ = 0;
  v1::EpisodeData data_;
};

}  // namespace mpdqn::actor
