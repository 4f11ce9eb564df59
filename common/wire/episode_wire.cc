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

void EpisodePieceToProto(const Episode& e, int64_t first, int64_t end, uint64_t key, bool ends,
                         v1::EpisodeData* d) {
  const int64_t s = e.observation_size, p = e.parameter_size, k = e.score_size;
  d->set_observation_size(e.observation_size);
  d->set_parameter_size(e.parameter_size);
  d->set_score_size(e.score_size);
  d->mutable_observations()->Assign(e.observations.begin() + first * s,
                                    e.observations.begin() + (end + 1) * s);
  d->mutable_actions()->Assign(e.actions.begin() + first, e.actions.begin() + end);
  d->mutable_params()->Assign(e.params.begin() + first * p, e.params.begin() + end * p);
  d->mutable_scores()->Assign(e.scores.begin() + first * k, e.scores.begin() + end * k);
  d->mutable_rewards()->Assign(e.rewards.begin() + first, e.rewards.begin() + end);
  d->set_terminal(ends && e.terminal);
  d->set_episode_key(key);
  d->set_first_step(static_cast<uint32_t>(first));
  d->set_continues(!ends);
}

}  // namespace mpdqn
