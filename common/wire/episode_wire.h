// Episode ⇄ mpdqn.v1.EpisodeData, for the actor → learner stream.
#pragma once

#include <cstdint>

#include "common/episode.h"
#include "mpdqn/v1/learner_service.pb.h"

namespace mpdqn {

// The transitions of `data` (a whole episode or one piece of one) as an Episode.
Episode EpisodeFromProto(const v1::EpisodeData& data);
void EpisodeToProto(const Episode& episode, v1::EpisodeData* out);
// Transitions [first, end) of `episode` (which may still be in progress: end <= its length)
// as one piece: observations s_first .. s_end, `terminal` only if `ends` and the episode's
// own flag says so. Sets episode_key, first_step and continues (= !ends); the caller sets
// goal_scored and policy_version. first < end.
void EpisodePieceToProto(const Episode& episode, int64_t first, int64_t end, uint64_t key,
                         bool ends, v1::EpisodeData* out);
// Whether `data` completes an episode: a whole episode, or the last piece of one.
inline bool EndsEpisode(const v1::EpisodeData& data) {
  return data.episode_key() == 0 || !data.continues();
}

}  // namespace mpdqn
