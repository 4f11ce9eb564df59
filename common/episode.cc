#include "common/episode.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace mpdqn {

double Episode::undiscounted_return() const {
  double sum = 0.0;
  for (double r : rewards) sum += r;
  return sum;
}

namespace {
template <typename T>
bool AllFinite(const std::vector<T>& v) {
  for (T x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}
}  // namespace

absl::Status Episode::Validate() const {
  const size_t t = actions.size();
  if (t == 0) return absl::InvalidArgumentError("episode has no transitions");
  if (observation_size <= 0 || parameter_size < 0 || score_size < 0) {
    return absl::InvalidArgumentError("episode has invalid sizes");
  }
  if (observations.size() != (t + 1) * observation_size) {
    return absl::InvalidArgumentError(absl::StrCat("episode of ", t, " steps needs ", (t + 1),
                                                   " observations of ", observation_size,
                                                   " values, got ", observations.size()));
  }
  if (params.size() != t * parameter_size || scores.size() != t * score_size ||
      rewards.size() != t) {
    return absl::InvalidArgumentError("episode parameter, score or reward count is wrong");
  }
  if (!AllFinite(observations) || !AllFinite(params) || !AllFinite(scores) || !AllFinite(rewards)) {
    return absl::InvalidArgumentError("episode holds NaN or Inf");
  }
  return absl::OkStatus();
}

}  // namespace mpdqn
