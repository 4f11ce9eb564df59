#include "common/rate_meter.h"

#include <algorithm>

namespace mpdqn {

RateMeter::RateMeter(int window_s)
    : window_s_(std::clamp(window_s, 1, kMaxWindow)), start_(absl::Now()) {}

void RateMeter::AdvanceLocked(int64_t second) const {
  if (second <= current_second_) return;
  const int64_t gap = std::min<int64_t>(second - current_second_, kMaxWindow + 1);
  for (int64_t s = 1; s <= gap; ++s) buckets_[(current_second_ + s) % (kMaxWindow + 1)] = 0;
  current_second_ = second;
}

void RateMeter::Add(uint64_t n, absl::Time now) {
  absl::MutexLock lock(&mu_);
  const int64_t second = absl::ToInt64Seconds(now - start_);
  AdvanceLocked(second);
  buckets_[current_second_ % (kMaxWindow + 1)] += n;
  total_ += n;
}

double RateMeter::PerSecond(absl::Time now) const {
  absl::MutexLock lock(&mu_);
  const absl::Duration since_start = now - start_;
  const int64_t second = absl::ToInt64Seconds(since_start);
  AdvanceLocked(second);
  uint64_t sum = 0;
  const int complete = static_cast<int>(std::min<int64_t>(window_s_, second));
  for (int s = 0; s <= complete; ++s) {
    sum += buckets_[(current_second_ - s + (kMaxWindow + 1)) % (kMaxWindow + 1)];
  }
  const double partial = absl::ToDoubleSeconds(since_start) - static_cast<double>(second);
  const double span = complete + partial;
  return span > 1e-3 ? sum / span : 0.0;
}

uint64_t RateMeter::total() const {
  absl::MutexLock lock(&mu_);
  return total_;
}

}  // namespace mpdqn
