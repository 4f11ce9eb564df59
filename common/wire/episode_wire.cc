#include "common/wire/episode_wire.h"

namespace mpdqn {

Episode EpisodeFromProto(const v1::EpisodeData& d) {
  Episode e;
  e.observation_size = d.observation_size();
  e.parameter_size = d.parameter_size();
  e.score_size = d.score_size();
  e.observations.assign(d.observations().begin(), d.observations().end());
  e.actions.assign(d.actions().begin(), d.actions().end());
  e.params.assign(d.params().begin(), d.params().end());
  e.scores.assign(d.scores().begin(), d.scores().end());
  e.rewards.assign(d.rewards().begin(), d.rewards().end());
  e.terminal = d.terminal();
  return e;
}

void EpisodeToProto(const Episode& e, v1::EpisodeData* d) {
  d->set_observation_size(e.observation_size);
  d->set_parameter_size(e.parameter_size);
  d->set_score_size(e.score_size);
  d->mutable_observations()->Assign(e.observations.begin(), e.observations.end());
  d->mutable_actions()->Assign(e.actions.begin(), e.actions.end());
  d->mutable_params()->Assign(e.params.begin(), e.params.end());
  d->mutable_scores()->Assign(e.scores.begin(), e.scores.end());
  d->mutable_rewards()->Assign(e.rewards.begin(), e.rewards.end());
  d->set_terminal(e.terminal);
}

}  // namespace mpdqn
