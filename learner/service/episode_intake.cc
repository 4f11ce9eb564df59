#include "learner/service/episode_intake.h"

#include "absl/strings/str_cat.h"
#include "common/status.h"
#include "common/wire/episode_wire.h"
#include "spdlog/spdlog.h"

namespace mpdqn::learner {

EpisodeIntake::EpisodeIntake(const EpisodeChecker* checker, const OpenEpisodesConfig& open,
                             bool per_step)
    : checker_(checker), per_step_(per_step), open_(open) {}

absl::StatusOr<CheckedRequest> EpisodeIntake::Check(const std::string& actor_id,
                                                    const v1::SubmitEpisodesRequest& request,
                                                    std::string* kind) const {
  const google::protobuf::RepeatedPtrField<v1::EpisodeData>& data = request.episodes();
  if (actor_id.size() > kMaxActorIdBytes) {
    *kind = "bad_actor_id";
    return absl::InvalidArgumentError(
        absl::StrCat("actor_id is ", actor_id.size(), " bytes; at most ", kMaxActorIdBytes));
  }
  const int abandoned = request.abandoned_episodes_size();
  if ((data.empty() && abandoned == 0) || data.size() > kMaxEpisodesPerRequest ||
      abandoned > kMaxAbandonedPerRequest) {
    *kind = "request_size";
    return absl::InvalidArgumentError(absl::StrCat(
        "a request carries 1 to ", kMaxEpisodesPerRequest, " episodes (0 with abandoned "
        "episodes) and at most ", kMaxAbandonedPerRequest, " abandoned episodes, got ",
        data.size(), " and ", abandoned));
  }
  if (request.evaluation()) {
    bool pieces = abandoned > 0;
    for (const v1::EpisodeData& d : data) pieces = pieces || d.episode_key() != 0;
    if (pieces) {
      *kind = "episode_piece";
      return absl::InvalidArgumentError("evaluation requests carry whole episodes only");
    }
  }
  CheckedRequest out;
  out.episodes.reserve(data.size());  // no reallocation after this: `checked` holds views
  for (const v1::EpisodeData& d : data) out.episodes.push_back(EpisodeFromProto(d));
  out.checked.reserve(out.episodes.size());
  for (size_t i = 0; i < out.episodes.size(); ++i) {
    auto c = checker_->Check(out.episodes[i], kind);
    if (!c.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("episode ", i, ": ", c.status().message()));
    }
    out.checked.push_back(*c);
  }
  return out;
}

absl::StatusOr<EpisodeIntake::Accepted> EpisodeIntake::Accept(
    const std::string& actor_id, const v1::SubmitEpisodesRequest& request,
    const CheckedRequest& checked, const Inserter& insert, std::string* kind) {
  absl::MutexLock lock(&mu_);
  const uint64_t stream = request.stream_id(), sequence = request.sequence();
  if (stream != 0) {
    auto it = accepted_.find(actor_id);
    if (it != accepted_.end() && it->second.first == stream && sequence <= it->second.second) {
      spdlog::debug("{}: request {} was stored before (resent after a reconnect)", actor_id,
                    sequence);
      Accepted duplicate;
      duplicate.duplicate = true;  // accepted before; its acknowledgement was lost
      return duplicate;
    }
  }
  MPDQN_RETURN_IF_ERROR(open_.Check(actor_id, stream, request.episodes(), checked.episodes, kind));
  if (journal_) {
    absl::Status written;
    if (request.actor_id() == actor_id) {
      written = journal_->Append(request);
    } else {  // a client that sent no actor id: the journal keeps the id it was counted under
      v1::SubmitEpisodesRequest named = request;
      named.set_actor_id(actor_id);
      written = journal_->Append(named);
    }
    if (!written.ok()) {
      *kind = "journal";
      spdlog::error("{}", written.ToString());
      return absl::UnavailableError(absl::StrCat(
          "the learner could not journal the request (not stored): ", written.message()));
    }
  }
  return Store(actor_id, request, checked, insert);
}

EpisodeIntake::Accepted EpisodeIntake::Store(const std::string& actor_id,
                                             const v1::SubmitEpisodesRequest& request,
                                             const CheckedRequest& checked,
                                             const Inserter& insert) {
  const uint64_t stream = request.stream_id();
  if (stream != 0) open_.UseStream(actor_id, stream);
  for (uint64_t key : request.abandoned_episodes()) open_.Abandon(actor_id, stream, key);
  Accepted out;
  out.stored.resize(checked.episodes.size());
  std::vector<Insertion> insertions;
  std::deque<Episode> assembled;  // alive until `insert` returns
  int64_t steps = 0, ended = 0;
  for (size_t i = 0; i < checked.episodes.size(); ++i) {
    const v1::EpisodeData& d = request.episodes(static_cast<int>(i));
    const Episode& episode = checked.episodes[i];
    StoredEpisode& s = out.stored[i];
    s.steps = episode.length();
    s.goal = d.goal_scored();
    s.policy_version = d.policy_version();
    if (d.episode_key() == 0) {  // a whole episode
      insertions.push_back({checked.checked[i], false, true});
      s.ends = s.whole = true;
      s.length = episode.length();
      s.episode_return = episode.undiscounted_return();
    } else {
      OpenEpisodes::Added added = open_.Add(actor_id, stream, d, episode);
      s.ends = added.ends;
      s.whole = added.whole;
      s.length = added.length;
      s.episode_return = added.episode_return;
      if (per_step_) {
        insertions.push_back({checked.checked[i], true, added.ends});  // sampleable at once
      } else if (added.ends) {
        // The whole episode (its known tail, after a restart) with its Monte-Carlo returns.
        // Its pieces passed the checker and the length limit, so it does too.
        assembled.push_back(std::move(added.assembled));
        auto whole = checker_->Check(assembled.back());
        if (whole.ok()) {
          insertions.push_back({*whole, false, true});
        } else {
          ++out.assembled_refused;
          spdlog::error("{}: an assembled episode failed its check: {}", actor_id,
                        whole.status().ToString());
        }
      }
    }
    steps += s.steps;
    ended += s.ends;
  }
  insert(insertions);
  open_count_ = open_.open();
  if (stream != 0) accepted_[actor_id] = {stream, request.sequence()};
  global_episodes_ += static_cast<uint64_t>(ended);
  steps_received_ += static_cast<uint64_t>(steps);
  return out;
}

v1::CheckpointMetadata EpisodeIntake::Position() const {
  absl::MutexLock lock(&mu_);
  v1::CheckpointMetadata m;
  m.set_global_episodes(global_episodes_.load());
  m.set_steps_received(steps_received_.load());
  if (journal_) {
    m.set_journal(true);
    m.set_journal_records(journal_->next_index());
  }
  for (const auto& [actor, sequence] : accepted_) {
    v1::AcceptedSequence* a = m.add_accepted();
    a->set_actor_id(actor);
    a->set_stream_id(sequence.first);
    a->set_sequence(sequence.second);
  }
  return m;
}

void EpisodeIntake::Restore(const v1::CheckpointMetadata& metadata) {
  absl::MutexLock lock(&mu_);
  for (const v1::AcceptedSequence& a : metadata.accepted()) {
    accepted_[a.actor_id()] = {a.stream_id(), a.sequence()};
  }
  global_episodes_ = metadata.global_episodes();
  steps_received_ = metadata.steps_received();
}

absl::Status EpisodeIntake::Replay(uint64_t index, bool counted,
                                   const v1::SubmitEpisodesRequest& request,
                                   const Inserter& insert) {
  if (counted) {
    absl::MutexLock lock(&mu_);
    if (request.stream_id() != 0) {
      accepted_[request.actor_id()] = {request.stream_id(), request.sequence()};
    }
    return absl::OkStatus();
  }
  // Stored again exactly as when it arrived: checked against this learner's domain (a journal
  // from another preset is refused), inserted, counted.
  std::string kind;
  absl::StatusOr<CheckedRequest> checked = Check(request.actor_id(), request, &kind);
  absl::MutexLock lock(&mu_);
  absl::Status s = checked.status();
  if (s.ok()) {
    s = open_.Check(request.actor_id(), request.stream_id(), request.episodes(),
                    checked->episodes, &kind);
  }
  if (!s.ok()) {
    return absl::DataLossError(absl::StrCat("episode journal request ", index, " ", s.message(),
                                            " (written by another preset?)"));
  }
  Store(request.actor_id(), request, *checked, insert);
  return absl::OkStatus();
}

void EpisodeIntake::AttachJournal(std::unique_ptr<EpisodeJournal> journal) {
  absl::MutexLock lock(&mu_);
  journal_ = std::move(journal);
}

void EpisodeIntake::DropJournalBefore(uint64_t index) {
  absl::MutexLock lock(&mu_);
  if (journal_) journal_->DropBefore(index);
}

}  // namespace mpdqn::learner
