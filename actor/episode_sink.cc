#include "actor/episode_sink.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <random>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "common/wire/episode_wire.h"
#include "common/wire/status_wire.h"
#include "spdlog/spdlog.h"

namespace mpdqn::actor {
namespace {

uint64_t RandomStreamId() {
  std::random_device rd;
  return (uint64_t{rd()} << 32 | rd()) | 1;  // never 0 (0 = no duplicate suppression)
}

}  // namespace

EpisodeSink::EpisodeSink(EpisodeSinkConfig config, const std::atomic<bool>* stop)
    : config_(std::move(config)),
      stop_(stop),
      window_(std::max<size_t>(1, config_.window)),
      stream_id_(config_.stream_id != 0 ? config_.stream_id : RandomStreamId()),
      backoff_(std::random_device{}(), stop, config_.backoff) {
  if (!config_.ack_log.empty()) {
    ack_log_fd_ = ::open(config_.ack_log.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (ack_log_fd_ < 0) spdlog::error("cannot open --ack_log {}", config_.ack_log);
  }
}

EpisodeSink::~EpisodeSink() {
  Reset();
  if (ack_log_fd_ >= 0) ::close(ack_log_fd_);
}

void EpisodeSink::Add(const v1::EpisodeData& episode, int64_t steps) {
  *batch_.request.add_episodes() = episode;
  batch_.steps += steps;
  if (EndsEpisode(episode)) ++batch_.episodes;
}

void EpisodeSink::Abandon(uint64_t episode_key) {
  batch_.request.add_abandoned_episodes(episode_key);
}

bool EpisodeSink::Send() {
  if (batch_.request.episodes().empty() && batch_.request.abandoned_episodes().empty()) {
    return true;
  }
  Pending p = std::move(batch_);
  batch_ = Pending();
  p.request.set_actor_id(config_.actor_id);
  p.request.set_evaluation(config_.evaluation);
  p.request.set_stream_id(stream_id_);
  {
    absl::MutexLock lock(&mu_);
    p.request.set_sequence(++sequence_);
    pending_.push_back(std::move(p));
  }
  return Drain(window_ - 1, absl::InfiniteFuture(), true);
}

bool EpisodeSink::Flush(absl::Time deadline) { return Drain(0, deadline, false); }

size_t EpisodeSink::unacknowledged() {
  absl::MutexLock lock(&mu_);
  size_t n = 0;
  for (const Pending& p : pending_) n += static_cast<size_t>(p.episodes);
  return n;
}

size_t EpisodeSink::pending_requests() {
  absl::MutexLock lock(&mu_);
  return pending_.size();
}

uint64_t EpisodeSink::retried() {
  absl::MutexLock lock(&mu_);
  return retried_;
}

uint64_t EpisodeSink::rejected() {
  absl::MutexLock lock(&mu_);
  return rejected_;
}

std::pair<int64_t, int64_t> EpisodeSink::accepted() {
  absl::MutexLock lock(&mu_);
  return {accepted_episodes_, accepted_steps_};
}

int64_t EpisodeSink::streams_opened() { return streams_opened_; }

// Writes what is queued and waits until at most `max_pending` requests are unacknowledged,
// reconnecting (and rewriting the unacknowledged ones) whenever the stream breaks or stalls.
bool EpisodeSink::Drain(size_t max_pending, absl::Time deadline, bool stop_on_signal) {
  while (!(stop_on_signal && stopping())) {
    if (!stream_ && !Connect()) {
      if (absl::Now() > deadline) return false;
      backoff_.Wait();
      continue;
    }
    if (!WriteQueued()) {
      spdlog::warn("episode stream to {} broke; reconnecting", config_.channel.target);
      Reset();
      if (absl::Now() > deadline) return false;
      backoff_.Wait();
      continue;
    }
    bool stalled = false;
    {
      absl::MutexLock lock(&mu_);
      auto ready = [&]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
        return pending_.size() <= max_pending || broken_ || written_ < pending_.size();
      };
      const absl::Duration wait =
          std::max(absl::Milliseconds(1),
                   std::min({absl::Milliseconds(200), deadline - absl::Now()}));
      mu_.AwaitWithTimeout(absl::Condition(&ready), wait);
      if (pending_.size() <= max_pending) {
        backoff_.Reset();
        return true;
      }
      stalled = !broken_ && written_ > 0 && absl::Now() - last_progress_ > config_.ack_timeout;
    }
    if (stalled) {
      spdlog::warn("learner {} acknowledged nothing for {}; reconnecting and resending",
                   config_.channel.target, absl::FormatDuration(config_.ack_timeout));
      Reset();
      continue;
    }
    if (absl::Now() > deadline) return false;
  }
  return false;
}

// Writes every queued request this stream has not carried yet; false if the stream broke.
bool EpisodeSink::WriteQueued() {
  while (true) {
    v1::SubmitEpisodesRequest request;
    {
      absl::MutexLock lock(&mu_);
      if (broken_) return false;
      if (written_ >= pending_.size()) return true;
      request = pending_[written_].request;
      ++written_;
    }
    if (!stream_->Write(request)) return false;
  }
}

void EpisodeSink::ReadAcks(Stream* stream) {
  v1::SubmitEpisodesResponse response;
  while (stream->Read(&response)) {
    absl::MutexLock lock(&mu_);
    last_progress_ = absl::Now();
    // Acknowledgements come in the order the requests were written; one for a sequence this
    // sink no longer holds (or never sent) acknowledges nothing.
    while (!pending_.empty() && pending_.front().request.sequence() <= response.sequence() &&
           written_ > 0) {
      Pending p = std::move(pending_.front());
      pending_.pop_front();
      --written_;
      if (p.request.sequence() != response.sequence()) {
        // Written before the one acknowledged but not acknowledged itself: the learner skipped
        // it, so it goes out again (same sequence; the learner drops it if it was stored).
        pending_.push_front(std::move(p));
        ++written_;
        break;
      }
      if (response.accepted()) {
        accepted_episodes_ += p.episodes;
        accepted_steps_ += p.steps;
        if (ack_log_fd_ >= 0) {
          const std::string line =
              absl::StrCat(config_.actor_id, " ", stream_id_, " ", p.request.sequence(), " ",
                           p.episodes, " ", p.steps, "\n");
          if (::write(ack_log_fd_, line.data(), line.size()) != static_cast<ssize_t>(line.size())) {
            spdlog::error("writing --ack_log failed");
          }
        }
      } else if (response.error().code() ==
                     static_cast<int>(absl::StatusCode::kDeadlineExceeded) ||
                 response.error().code() == static_cast<int>(absl::StatusCode::kUnavailable)) {
        // Back-pressure timeout, or a learner that could not store it now (shutting down, its
        // journal not writable). The learner stores nothing written after it on this stream
        // (it ends the stream), so it and the ones after it go out again in order, with their
        // sequence numbers, on a new stream: the pieces of an episode keep their order.
        pending_.push_front(std::move(p));
        ++written_;
        ++retried_;
        broken_ = true;
        return;
      } else {
        rejected_ += static_cast<uint64_t>(p.episodes);
        spdlog::warn("learner rejected {} episodes: {}", p.episodes,
                     StatusFromProto(response.error()).ToString());
      }
    }
  }
  absl::MutexLock lock(&mu_);
  broken_ = true;
}

bool EpisodeSink::Connect() {
  auto stub = config_.stubs ? config_.stubs() : ChannelStubFactory(config_.channel)();
  if (!stub.ok()) return false;
  stub_ = std::move(*stub);
  context_ = std::make_unique<grpc::ClientContext>();
  PrepareContext(context_.get(), config_.channel, absl::InfiniteDuration());
  stream_ = stub_->SubmitEpisodes(context_.get());
  if (!stream_) return false;
  ++streams_opened_;
  {
    absl::MutexLock lock(&mu_);
    broken_ = false;
    written_ = 0;  // a new stream carries every unacknowledged request again
    last_progress_ = absl::Now();
  }
  reader_ = std::thread(&EpisodeSink::ReadAcks, this, stream_.get());
  return true;
}

void EpisodeSink::Reset() {
  if (stream_) {
    context_->TryCancel();
    if (reader_.joinable()) reader_.join();
    stream_->Finish().ok();
  }
  stream_.reset();
  context_.reset();
}

}  // namespace mpdqn::actor
