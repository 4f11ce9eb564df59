// EpisodeJournal: an append-only log of the training requests the learner accepted, in the
// order it stored them. The learner appends a request before it acknowledges it, so a learner
// killed without a final checkpoint (SIGKILL, OOM, a node lost) loses none of the episodes it
// acknowledged: on --resume it loads the newest checkpoint, which says how many records it
// already counts, and stores the records after those again (Learner::Resume).
//
// Files: <dir>/journal-<index of its first record, 20 digits>.log, a new one every
// `segment_bytes`. A record is [payload bytes: u32 LE][CRC-32 of the payload: u32 LE][payload:
// a serialized SubmitEpisodesRequest, actor_id resolved]. Only a torn tail is dropped: a bad
// record that is the last thing in the last file (cut short by its end, or ending exactly
// there) with no whole record after its header — what a crash in the middle of an append
// leaves, never acknowledged; the file is truncated to the last whole record. Damage anywhere
// else is DataLoss, naming the file and offset: the journal never guesses. A failed write or
// fdatasync refuses that request and every later one (UNAVAILABLE: actors resend) until the
// file has been cut back to its acknowledged records and synced. Files are created and
// removed with a sync of the directory. Durability: a record is in the kernel's page cache
// when Append returns (survives the process being killed); with `fsync` it is on disk too
// (survives the machine: fdatasync per record, slower). Torch-free.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "learner/storage/durable_file.h"
#include "mpdqn/v1/learner_service.pb.h"

namespace mpdqn::learner {

class EpisodeJournal {
 public:
  static constexpr uint64_t kDefaultSegmentBytes = 64ull << 20;
  static constexpr uint32_t kMaxRecordBytes = 256u << 20;

  // Called by Open for every intact record, in order, with its index (0 = the first record
  // ever appended; earlier segments may have been dropped).
  using Visitor = std::function<absl::Status(uint64_t index, const v1::SubmitEpisodesRequest&)>;
  // Opens (creates) the journal in `dir`, reads every record through `visit` (may be null),
  // truncates a torn tail and positions appends after the last record.
  static absl::StatusOr<std::unique_ptr<EpisodeJournal>> Open(
      const std::string& dir, bool fsync, const Visitor& visit,
      uint64_t segment_bytes = kDefaultSegmentBytes);
  // Reads the records of the journal in `dir` without changing anything (a torn tail is
  // skipped): for tools and tests, while no learner writes it. NotFound if there is no `dir`.
  static absl::Status Read(const std::string& dir, const Visitor& visit);
  ~EpisodeJournal();
  EpisodeJournal(const EpisodeJournal&) = delete;
  EpisodeJournal& operator=(const EpisodeJournal&) = delete;

  // Appends one record (index next_index()); written (and synced, with fsync) when it returns.
  // UNAVAILABLE when it could not be (nothing acknowledged is lost; retry later).
  absl::Status Append(const v1::SubmitEpisodesRequest& request);
  // The index the next record gets = records appended since the journal began.
  uint64_t next_index() const { return next_index_; }
  // Deletes the files whose records all have indices below `index` (never the current one).
  void DropBefore(uint64_t index);
  const std::string& dir() const { return dir_; }

 private:
  EpisodeJournal(std::string dir, bool fsync, uint64_t segment_bytes)
      : dir_(std::move(dir)), fsync_(fsync), segment_bytes_(segment_bytes) {}
  absl::Status StartSegment();  // a new file at next_index_
  absl::Status Recover();       // after a failed append: cut back to segment_size_, sync

  const std::string dir_;
  const bool fsync_;
  const uint64_t segment_bytes_;
  uint64_t next_index_ = 0;
  int fd_ = -1;
  uint64_t segment_size_ = 0;  // bytes of acknowledged records in the open file
  std::string segment_path_;   // the open file (named in errors)
  bool broken_ = false;        // an append failed: Recover before the next one
};

}  // namespace mpdqn::learner
