// OpenEpisodes: the learner's table of partial episodes (SubmitEpisodes pieces, see
// learner_service.proto) whose last piece has not arrived, per (actor id, stream id, episode
// key). It checks that each piece continues its episode — first_step, the repeated
// observation, the length limit — and, for a learner that inserts whole episodes (mixed n-step
// targets need every step's Monte-Carlo return), keeps the transitions until the last piece.
// Bounded: at most max_open episodes and max_kept_steps kept transitions; past either, the
// least recently continued episode is dropped (counted), and a later piece of it is stored as
// a tail, as after a learner restart. Torch-free; not thread-safe (the Learner holds it under
// its core mutex).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "absl/status/status.h"
#include "common/episode.h"
#include "mpdqn/v1/learner_service.pb.h"

namespace mpdqn::learner {

struct OpenEpisodesConfig {
  int32_t max_length = 0;          // the domain's max_episode_steps (0 = no limit)
  bool keep_transitions = false;   // assemble whole episodes (else only track continuity)
  size_t max_open = 65536;
  int64_t max_kept_steps = int64_t{1} << 21;
};

class OpenEpisodes {
 public:
  explicit OpenEpisodes(const OpenEpisodesConfig& config) : config_(config) {}

  // Checks the episodes and pieces of one request (data[i], converted to episodes[i] and each
  // already valid on its own) against the table and each other, in order, changing nothing:
  // InvalidArgument "episode i: ..." with `kind` episode_piece or episode_length.
  absl::Status Check(const std::string& actor, uint64_t stream,
                     const google::protobuf::RepeatedPtrField<v1::EpisodeData>& data,
                     const std::vector<Episode>& episodes, std::string* kind) const;

  struct Added {
    bool ends = false;     // the piece completed its episode
    bool whole = false;    // ... and every piece of it was seen, so its length and return are
    int64_t length = 0;    // transitions so far (the episode's length when it ends whole)
    double episode_return = 0.0;  // undiscounted, so far
    // keep_transitions and ends: the episode assembled from its pieces (from its first piece
    // seen, if it is a tail).
    Episode assembled;
  };
  // Records a piece Check accepted (episode_key != 0).
  Added Add(const std::string& actor, uint64_t stream, const v1::EpisodeData& data,
            const Episode& piece);
  // The actor says the episode gets no further piece.
  void Abandon(const std::string& actor, uint64_t stream, uint64_t key);
  // `actor` now writes on `stream`: its episodes left open on other streams (an earlier process
  // under the same id) are dropped.
  void UseStream(const std::string& actor, uint64_t stream);

  size_t open() const { return open_.size(); }
  int64_t kept_steps() const { return kept_steps_; }
  uint64_t dropped() const { return dropped_; }  // for the bounds, abandoned or left behind
  uint64_t tails() const { return tails_; }      // pieces whose earlier pieces were not seen

 private:
  using Key = std::tuple<std::string, uint64_t, uint64_t>;  // actor, stream, episode key
  struct Open {
    int64_t next_step = 0;
    std::vector<float> last_observation;
    double episode_return = 0.0;
    bool whole = true;
    uint64_t touched = 0;
    Episode kept;
  };
  void Erase(std::map<Key, Open>::iterator it);
  void Enforce();

  const OpenEpisodesConfig config_;
  std::map<Key, Open> open_;
  std::map<uint64_t, Key> by_touch_;  // least recently continued first
  std::map<std::string, uint64_t> stream_of_;
  uint64_t clock_ = 0, dropped_ = 0, tails_ = 0;
  int64_t kept_steps_ = 0;
};

}  // namespace mpdqn::learner
