#include "actor/episode_pieces.h"

#include "common/wire/episode_wire.h"

namespace mpdqn::actor {

void EpisodePieces::AbandonOpen() {
  for (size_t i = 0; i < key_.size(); ++i) {
    if (sent_[i] > 0) sink_->Abandon(key_[i]);
    sent_[i] = 0;
    key_[i] = ++last_key_;
  }
}

bool EpisodePieces::Finish(const FinishedEpisode& f) {
  const size_t i = static_cast<size_t>(f.env);
  const int64_t first = sent_[i];
  const uint64_t key = key_[i];
  key_[i] = ++last_key_;
  sent_[i] = 0;
  if (!f.counted) {  // past the budget
    if (first > 0) sink_->Abandon(key);
    return false;
  }
  data_.Clear();
  if (piece_steps_ > 0) {
    EpisodePieceToProto(f.episode, first, f.episode.length(), key, /*ends=*/true, &data_);
  } else {
    EpisodeToProto(f.episode, &data_);
  }
  data_.set_goal_scored(f.summary.goal);
  data_.set_policy_version(f.policy_version);
  sink_->Add(data_, f.episode.length() - first);
  return true;
}

void EpisodePieces::AddPieces(const PolicyActor& acting, uint64_t policy_version) {
  if (piece_steps_ <= 0) return;
  for (size_t i = 0; i < key_.size(); ++i) {
    const Episode& e = acting.episode_in_progress(static_cast<int>(i));
    if (e.length() - sent_[i] < piece_steps_) continue;
    data_.Clear();
    EpisodePieceToProto(e, sent_[i], e.length(), key_[i], /*ends=*/false, &data_);
    data_.set_policy_version(policy_version);
    sink_->Add(data_, e.length() - sent_[i]);
    sent_[i] = e.length();
  }
}

}  // namespace mpdqn::actor
