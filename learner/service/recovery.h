// Recovery: the learner's state on disk and back. Checkpoints (CheckpointStore: weights and a
// v1::CheckpointMetadata, durable and checked) and the episode journal (EpisodeJournal) in one
// directory. Write stores weights already serialised in memory with the intake's Position and
// only then drops the journal records no kept checkpoint needs; Resume loads the newest
// checkpoint that checks (an older kept one when it does not, with a warning), restores the
// intake's counts and stores again every journal record after it. Torch-free: the caller loads
// weights; it runs no disk I/O under the caller's update lock.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "learner/service/episode_intake.h"
#include "learner/storage/checkpoint_store.h"

namespace mpdqn::learner {

struct RecoveryConfig {
  std::string dir;  // empty = no checkpoints, no journal
  int keep_checkpoints = 3;
  bool journal = true;
  bool journal_fsync = false;  // fdatasync each record (survives the machine, not only the process)
};

class Recovery {
 public:
  explicit Recovery(const RecoveryConfig& config)
      : config_(config), store_(config.dir, config.keep_checkpoints) {}

  bool enabled() const { return !config_.dir.empty(); }
  // A new run: FailedPrecondition when the directory holds an earlier run's checkpoints or
  // journal records; else the intake journals into it from now on.
  absl::Status StartFresh(EpisodeIntake* intake);

  struct Resumed {
    std::string from;           // the checkpoint's path, or "the journal alone"
    uint64_t records = 0;       // journal requests stored again
    uint64_t episodes = 0;      // ... and their episodes and pieces
  };
  // Loads through `load(path)` (DataLoss: the next older one is tried), restores the intake's
  // counts, replays the journal through `insert`, and attaches the journal to the intake.
  // NotFound when the directory holds neither a checkpoint nor a journal record; DataLoss when
  // no kept checkpoint loads or the journal does not continue the checkpoint.
  absl::StatusOr<Resumed> Resume(const std::function<absl::Status(const std::string&)>& load,
                                 EpisodeIntake* intake, const EpisodeIntake::Inserter& insert);

  // checkpoint-<updates>.pt from `weights` (an agent's SaveToBytes) and `position` (the
  // intake's, taken with the weights); then drops the journal files no kept checkpoint needs.
  // One write at a time.
  absl::StatusOr<std::string> Write(int64_t updates, const std::string& weights,
                                    const v1::CheckpointMetadata& position,
                                    EpisodeIntake* intake);

  const CheckpointStore& store() const { return store_; }

 private:
  std::string JournalDir() const { return config_.dir + "/journal"; }

  const RecoveryConfig config_;
  CheckpointStore store_;
  absl::Mutex write_mu_;
};

}  // namespace mpdqn::learner
