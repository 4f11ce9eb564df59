// EpisodeSummary: what an episode's end reports. Torch-free.
#pragma once

#include "mpdqn/v1/env_service.pb.h"

namespace mpdqn::actor {

// What an episode's end reports (for progress, status and evaluation).
struct EpisodeSummary {
  double episode_return = 0.0;
  int length = 0;
  bool goal = false;
  v1::EndReason end_reason = v1::END_REASON_UNSPECIFIED;
};

}  // namespace mpdqn::actor
