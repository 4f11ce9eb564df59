#include "learner/service/open_episodes.h"

#include <cstring>

#include "absl/strings/str_cat.h"

namespace mpdqn::learner {
namespace {

absl::Status Refuse(int i, const std::string& what, const char* kind_name, std::string* kind) {
  if (kind) *kind = kind_name;
  return absl::InvalidArgumentError(absl::StrCat("episode ", i, ": ", what));
}

}  // namespace

absl::Status OpenEpisodes::Check(const std::string& actor, uint64_t stream,
                                 const google::protobuf::RepeatedPtrField<v1::EpisodeData>& data,
                                 const std::vector<Episode>& episodes, std::string* kind) const {
  // Where the episodes touched earlier in this request stand: key -> (next step, last
  // observation, ended).
  struct Seen {
    int64_t next_step;
    const float* last_observation;
    bool ended;
  };
  std::map<uint64_t, Seen> seen;
  for (int i = 0; i < data.size(); ++i) {
    const v1::EpisodeData& d = data[i];
    const Episode& e = episodes[static_cast<size_t>(i)];
    const uint64_t key = d.episode_key();
    if (key == 0) {
      if (d.first_step() != 0 || d.continues()) {
        return Refuse(i, "a whole episode (episode_key 0) has first_step 0 and continues false",
                      "episode_piece", kind);
      }
      continue;
    }
    if (stream == 0) return Refuse(i, "pieces of an episode need a stream_id", "episode_piece", kind);
    if (d.continues() && (d.terminal() || d.goal_scored())) {
      return Refuse(i, "terminal and goal_scored belong on an episode's last piece",
                    "episode_piece", kind);
    }
    const int64_t first = d.first_step(), end = first + e.length();
    if (config_.max_length > 0 && end > config_.max_length) {
      return Refuse(i, absl::StrCat("the piece ends at step ", end, ", past the domain's limit of ",
                                    config_.max_length),
                    "episode_length", kind);
    }
    const size_t s = static_cast<size_t>(e.observation_size);
    const float* first_observation = e.observations.data();
    int64_t expected = -1;  // -1: not held (a new episode or a tail)
    const float* previous = nullptr;
    if (auto it = seen.find(key); it != seen.end()) {
      if (it->second.ended) {
        return Refuse(i, absl::StrCat("episode_key ", key, " ended earlier in this request"),
                      "episode_piece", kind);
      }
      expected = it->second.next_step;
      previous = it->second.last_observation;
    } else if (auto held = open_.find(Key(actor, stream, key)); held != open_.end()) {
      expected = held->second.next_step;
      previous = held->second.last_observation.data();
    }
    if (expected >= 0) {
      if (first != expected) {
        return Refuse(i, absl::StrCat("episode_key ", key, ": first_step ", first,
                                      " but the pieces so far end at step ", expected),
                      "episode_piece", kind);
      }
      if (std::memcmp(previous, first_observation, s * sizeof(float)) != 0) {
        return Refuse(i, absl::StrCat("episode_key ", key, ": observations[0] is not the last "
                                      "observation of the piece before"),
                      "episode_piece", kind);
      }
    }
    seen[key] = Seen{end, e.observations.data() + static_cast<size_t>(e.length()) * s,
                     !d.continues()};
  }
  return absl::OkStatus();
}

OpenEpisodes::Added OpenEpisodes::Add(const std::string& actor, uint64_t stream,
                                      const v1::EpisodeData& d, const Episode& piece) {
  Added added;
  const Key key(actor, stream, d.episode_key());
  auto it = open_.find(key);
  if (it == open_.end()) {
    it = open_.emplace(key, Open()).first;
    Open& o = it->second;
    o.next_step = d.first_step();
    o.whole = d.first_step() == 0;
    if (!o.whole) ++tails_;
    if (config_.keep_transitions) {
      o.kept = piece;
      kept_steps_ += piece.length();
    }
  } else {
    by_touch_.erase(it->second.touched);
    if (config_.keep_transitions) {
      Episode& k = it->second.kept;
      const size_t s = static_cast<size_t>(piece.observation_size);
      k.observations.insert(k.observations.end(), piece.observations.begin() + s,
                            piece.observations.end());
      k.actions.insert(k.actions.end(), piece.actions.begin(), piece.actions.end());
      k.params.insert(k.params.end(), piece.params.begin(), piece.params.end());
      k.scores.insert(k.scores.end(), piece.scores.begin(), piece.scores.end());
      k.rewards.insert(k.rewards.end(), piece.rewards.begin(), piece.rewards.end());
      kept_steps_ += piece.length();
    }
  }
  Open& o = it->second;
  o.next_step += piece.length();
  o.episode_return += piece.undiscounted_return();
  const size_t s = static_cast<size_t>(piece.observation_size);
  o.last_observation.assign(piece.observations.end() - static_cast<std::ptrdiff_t>(s),
                            piece.observations.end());
  added.length = o.next_step;
  added.episode_return = o.episode_return;
  if (!d.continues()) {
    added.ends = true;
    added.whole = o.whole;
    if (config_.keep_transitions) {
      added.assembled = std::move(o.kept);
      added.assembled.terminal = piece.terminal;
      kept_steps_ -= added.assembled.length();
    }
    open_.erase(it);
    return added;
  }
  o.touched = ++clock_;
  by_touch_[o.touched] = key;
  Enforce();
  return added;
}

void OpenEpisodes::Erase(std::map<Key, Open>::iterator it) {
  kept_steps_ -= it->second.kept.length();
  by_touch_.erase(it->second.touched);
  open_.erase(it);
}

void OpenEpisodes::Enforce() {
  while (!by_touch_.empty() &&
         (open_.size() > config_.max_open || kept_steps_ > config_.max_kept_steps)) {
    auto oldest = open_.find(by_touch_.begin()->second);
    Erase(oldest);
    ++dropped_;
  }
}

void OpenEpisodes::Abandon(const std::string& actor, uint64_t stream, uint64_t key) {
  if (auto it = open_.find(Key(actor, stream, key)); it != open_.end()) {
    Erase(it);
    ++dropped_;
  }
}

void OpenEpisodes::UseStream(const std::string& actor, uint64_t stream) {
  auto [it, inserted] = stream_of_.try_emplace(actor, stream);
  if (inserted || it->second == stream) return;
  it->second = stream;
  for (auto o = open_.lower_bound(Key(actor, 0, 0));
       o != open_.end() && std::get<0>(o->first) == actor;) {
    if (std::get<1>(o->first) == stream) {
      ++o;
      continue;
    }
    auto next = std::next(o);
    Erase(o);
    ++dropped_;
    o = next;
  }
}

}  // namespace mpdqn::learner
