// Episode ⇄ mpdqn.v1.EpisodeData, for the actor → learner stream.
#pragma once

#include "common/episode.h"
#include "mpdqn/v1/learner_service.pb.h"

namespace mpdqn {

Episode EpisodeFromProto(const v1::EpisodeData& data);
void EpisodeToProto(const Episode& episode, v1::EpisodeData* out);

}  // namespace mpdqn
