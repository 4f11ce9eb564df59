// EpisodeIntake: how a training request becomes replay contents. Check (no state, any thread):
// the request's limits and every episode against the replay's checker. Accept (one request at
// a time, under the intake's own lock): the duplicate check of (actor, stream, sequence), the
// continuity of partial episodes (OpenEpisodes), the journal append, and the hand-over of what
// to insert to the caller's Inserter — in journal order, so the journal, the replay and the
// counts always agree. The learner's update lock is taken only by the Inserter, for memory
// work: no disk I/O ever runs under it. The counts a checkpoint records (the global episode
// count, the steps, the journal position, every actor's last sequence) live here and are read
// in one piece (Position).
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "learner/replay/replay_memory.h"
#include "learner/service/learner_stats.h"
#include "learner/service/open_episodes.h"
#include "learner/storage/episode_journal.h"
#include "mpdqn/v1/checkpoint.pb.h"
#include "mpdqn/v1/learner_service.pb.h"

namespace mpdqn::learner {

// A request's episodes converted and each accepted by the replay's checker (`checked[i]`
// refers to `episodes[i]`; moving keeps the references valid, copying would not).
struct CheckedRequest {
  CheckedRequest() = default;
  CheckedRequest(CheckedRequest&&) = default;
  CheckedRequest& operator=(CheckedRequest&&) = default;
  CheckedRequest(const CheckedRequest&) = delete;
  CheckedRequest& operator=(const CheckedRequest&) = delete;
  std::vector<Episode> episodes;
  std::vector<CheckedEpisode> checked;
};

// One thing an accepted request puts into replay: a whole episode (a whole one sent, or one
// assembled from its pieces), or the transitions of a piece as they arrive (per-step insertion).
struct Insertion {
  CheckedEpisode episode;
  bool steps = false;  // InsertSteps(episode, ended) instead of Insert(episode)
  bool ended = false;
};

class EpisodeIntake {
 public:
  static constexpr int kMaxEpisodesPerRequest = 4096;
  static constexpr int kMaxAbandonedPerRequest = 4096;
  static constexpr size_t kMaxActorIdBytes = 128;

  // `checker` (the replay's, immutable) outlives the intake. per_step: pieces go into replay
  // step by step (one-step targets); else whole episodes, assembled from their pieces.
  EpisodeIntake(const EpisodeChecker* checker, const OpenEpisodesConfig& open, bool per_step);

  // The request's limits and each episode: InvalidArgument with the refusal's `kind`.
  absl::StatusOr<CheckedRequest> Check(const std::string& actor_id,
                                       const v1::SubmitEpisodesRequest& request,
                                       std::string* kind) const;

  // Inserts into replay, under the caller's update lock; called with the intake's lock held.
  using Inserter = std::function<void(const std::vector<Insertion>&)>;
  struct Accepted {
    bool duplicate = false;            // stored before: acknowledged again, nothing stored
    std::vector<StoredEpisode> stored;  // what each episode or piece added
    int assembled_refused = 0;         // assembled episodes the checker refused (not stored)
  };
  // Stores a checked training request: InvalidArgument (kind episode_piece, episode_length)
  // when a piece does not continue its episode; Unavailable (kind journal) when the journal
  // could not take it. Nothing is stored then.
  absl::StatusOr<Accepted> Accept(const std::string& actor_id,
                                  const v1::SubmitEpisodesRequest& request,
                                  const CheckedRequest& checked, const Inserter& insert,
                                  std::string* kind);

  // Recovery. The counts and positions a checkpoint records, in one piece: the global episode
  // count, the steps, the journal position and every actor's last accepted sequence.
  v1::CheckpointMetadata Position() const;
  // A checkpoint's counts, before the journal records after it are replayed.
  void Restore(const v1::CheckpointMetadata& metadata);
  // A journal record at `index`: counted by the checkpoint (only its sequence is restored) or
  // stored again as when it arrived (DataLoss when it does not check: another preset's).
  absl::Status Replay(uint64_t index, bool counted, const v1::SubmitEpisodesRequest& request,
                      const Inserter& insert);
  // The journal appends go to from now on (null: none).
  void AttachJournal(std::unique_ptr<EpisodeJournal> journal);
  // Drops the journal files whose records are all below `index`.
  void DropJournalBefore(uint64_t index);

  uint64_t global_episodes() const { return global_episodes_.load(); }
  uint64_t steps_received() const { return steps_received_.load(); }
  // Partial episodes whose last piece has not arrived (read without waiting for an append).
  size_t open_episodes() const { return open_count_.load(); }

 private:
  // Inserts a request that passed every check and counts it.
  Accepted Store(const std::string& actor_id, const v1::SubmitEpisodesRequest& request,
                 const CheckedRequest& checked, const Inserter& insert)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const EpisodeChecker* const checker_;
  const bool per_step_;
  mutable absl::Mutex mu_;
  OpenEpisodes open_ ABSL_GUARDED_BY(mu_);
  std::unique_ptr<EpisodeJournal> journal_ ABSL_GUARDED_BY(mu_);
  // Per actor id: the stream id and highest sequence of its last accepted training request.
  std::map<std::string, std::pair<uint64_t, uint64_t>> accepted_ ABSL_GUARDED_BY(mu_);
  // Written under mu_, read without it.
  std::atomic<uint64_t> global_episodes_{0}, steps_received_{0};
  std::atomic<size_t> open_count_{0};
};

}  // namespace mpdqn::learner
