#include "learner/service/recovery.h"

#include <algorithm>
#include <fstream>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/status.h"
#include "spdlog/spdlog.h"

namespace mpdqn::learner {

absl::Status Recovery::StartFresh(EpisodeIntake* intake) {
  if (!enabled()) return absl::OkStatus();
  if (auto newest = store_.Newest(); newest.ok()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "--checkpoint_dir ", config_.dir, " holds an earlier run's checkpoints (", newest->path,
        "): pass --resume (or --resume_if_any) to go on with it, or choose another directory"));
  }
  if (!config_.journal) return absl::OkStatus();
  MPDQN_ASSIGN_OR_RETURN(std::unique_ptr<EpisodeJournal> journal,
                   EpisodeJournal::Open(JournalDir(), config_.journal_fsync, nullptr));
  if (journal->next_index() > 0) {
    return absl::FailedPreconditionError(absl::StrCat(
        "--checkpoint_dir ", config_.dir, " holds an earlier run's episode journal (",
        journal->next_index(), " requests): pass --resume (or --resume_if_any) to go on with "
        "it, or choose another directory"));
  }
  intake->AttachJournal(std::move(journal));
  return absl::OkStatus();
}

absl::StatusOr<Recovery::Resumed> Recovery::Resume(
    const std::function<absl::Status(const std::string&)>& load, EpisodeIntake* intake,
    const EpisodeIntake::Inserter& insert) {
  const std::vector<StoredCheckpoint> kept = store_.List(CheckpointChecks::kMetadataAndWeights);
  // The newest checkpoint that checks and loads; an older kept one when it does not (the
  // journal keeps every record the oldest kept checkpoint needs).
  const StoredCheckpoint* newest = nullptr;
  std::vector<std::string> refused;
  for (const StoredCheckpoint& c : kept) {
    absl::Status s = c.metadata.status();
    if (s.ok()) s = load(c.path);
    if (s.ok()) {
      newest = &c;
      break;
    }
    spdlog::warn("checkpoint {} is not loaded: {}", c.path, s.ToString());
    refused.push_back(std::string(s.message()));
  }
  if (!kept.empty() && newest == nullptr) {
    return absl::DataLossError(absl::StrCat("no checkpoint in '", config_.dir,
                                            "' loads: ", absl::StrJoin(refused, "; ")));
  }
  if (newest != nullptr && newest != &kept.front()) {
    spdlog::warn("resuming from the older checkpoint {}{}", newest->path,
                 config_.journal ? " and the journal after it"
                                 : ": without a journal, episodes accepted after it are lost");
  }
  Resumed out;
  out.from = newest != nullptr ? newest->path : std::string("the journal alone");
  uint64_t counted = 0;  // journal records the checkpoint's counts include
  if (newest != nullptr) {
    intake->Restore(*newest->metadata);
    if (newest->metadata->journal()) counted = newest->metadata->journal_records();
  }
  bool any_record = false;
  if (config_.journal && enabled()) {
    auto visit = [&](uint64_t index, const v1::SubmitEpisodesRequest& r) -> absl::Status {
      if (!any_record && index > counted) {
        return absl::DataLossError(absl::StrCat(
            "the episode journal begins at request ", index, " but the checkpoint (",
            out.from, ") counts only ", counted));
      }
      any_record = true;
      MPDQN_RETURN_IF_ERROR(intake->Replay(index, index < counted, r, insert));
      if (index >= counted) {
        ++out.records;
        out.episodes += static_cast<uint64_t>(r.episodes_size());
      }
      return absl::OkStatus();
    };
    MPDQN_ASSIGN_OR_RETURN(std::unique_ptr<EpisodeJournal> journal,
                     EpisodeJournal::Open(JournalDir(), config_.journal_fsync, visit));
    if (journal->next_index() < counted) {
      return absl::DataLossError(absl::StrCat("the checkpoint ", out.from, " counts ", counted,
                                              " journal requests but the journal holds ",
                                              journal->next_index()));
    }
    intake->AttachJournal(std::move(journal));
  }
  if (newest == nullptr && !any_record) {
    return absl::NotFoundError(
        absl::StrCat("no checkpoint and no journal in '", config_.dir, "'"));
  }
  return out;
}

absl::StatusOr<std::string> Recovery::Write(int64_t updates, const std::string& weights,
                                            const v1::CheckpointMetadata& position,
                                            EpisodeIntake* intake) {
  if (!enabled()) return absl::FailedPreconditionError("no --checkpoint_dir configured");
  absl::MutexLock lock(&write_mu_);
  auto save = [&](const std::string& tmp) -> absl::Status {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(weights.data(), static_cast<std::streamsize>(weights.size()));
    out.close();
    if (!out) return absl::InternalError(absl::StrCat("writing '", tmp, "' failed"));
    return absl::OkStatus();
  };
  MPDQN_ASSIGN_OR_RETURN(std::string path, store_.Write(updates, save, position));
  if (position.journal()) {
    // Records every kept checkpoint counts are needed no more (the checkpoint is durable by
    // now). A kept checkpoint that does not check keeps every record: a resume may fall back.
    uint64_t needed = position.journal_records();
    for (const StoredCheckpoint& c : store_.List(CheckpointChecks::kMetadata)) {
      const bool counts = c.metadata.ok() && c.metadata->journal();
      needed = std::min(needed, counts ? c.metadata->journal_records() : uint64_t{0});
    }
    intake->DropJournalBefore(needed);
  }
  return path;
}

}  // namespace mpdqn::learner
