#include "common/episode.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "common/status.h"

namespace mpdqn {

double Episode::undiscounted_return() const {
  double sum = 0.0;
  for (double r : rewards) sum += r;
  return sum;
}

namespace {
// Index of the first value that is not finite or whose magnitude exceeds `max_abs`; -1 if none.
template <typename T>
int64_t FirstBadValue(const std::vector<T>& v, double max_abs) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || std::fabs(static_cast<double>(v[i])) > max_abs) {
      return static_cast<int64_t>(i);
    }
  }
  return -1;
}

template <typename T>
absl::Status CheckValues(const char* field, const std::vector<T>& v, double max_abs) {
  const int64_t i = FirstBadValue(v, max_abs);
  if (i < 0) return absl::OkStatus();
  if (!std::isfinite(v[i])) {
    return absl::InvalidArgumentError(absl::StrCat(field, "[", i, "] is ", v[i]));
  }
  return absl::InvalidArgumentError(absl::StrCat(field, "[", i, "] = ", v[i],
                                                 ": magnitude above ", max_abs));
}
}  // namespace

absl::Status Episode::Validate() const {
  RETURN_IF_ERROR(CheckCounts());
  const double inf = std::numeric_limits<double>::infinity();
  RETURN_IF_ERROR(CheckValues("observations", observations, inf));
  RETURN_IF_ERROR(CheckValues("params", params, inf));
  RETURN_IF_ERROR(CheckValues("scores", scores, inf));
  RETURN_IF_ERROR(CheckValues("rewards", rewards, inf));
  return absl::OkStatus();
}

absl::Status Episode::CheckCounts() const {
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
    return absl::InvalidArgumentError(absl::StrCat(
        "episode of ", t, " steps needs ", t * parameter_size, " params, ", t * score_size,
        " scores and ", t, " rewards, got ", params.size(), ", ", scores.size(), ", ",
        rewards.size()));
  }
  return absl::OkStatus();
}

absl::Status ValidateEpisode(const Episode& e, const EpisodeLimits& limits, std::string* kind) {
  auto refuse = [kind](const char* k, absl::Status s) {
    if (kind) *kind = k;
    return s;
  };
  if (e.observation_size != limits.observation_size ||
      e.parameter_size != limits.parameter_size || e.score_size != limits.score_size) {
    return refuse("episode_shape", absl::InvalidArgumentError(absl::StrCat(
        "episode shape (observation_size ", e.observation_size, ", parameter_size ",
        e.parameter_size, ", score_size ", e.score_size, ") does not match the receiver's (",
        limits.observation_size, ", ", limits.parameter_size, ", ", limits.score_size, ")")));
  }
  if (limits.max_length > 0 && e.actions.size() > static_cast<size_t>(limits.max_length)) {
    return refuse("episode_length", absl::InvalidArgumentError(absl::StrCat(
        "episode of ", e.actions.size(), " transitions exceeds the domain's limit of ",
        limits.max_length)));
  }
  if (absl::Status s = e.CheckCounts(); !s.ok()) return refuse("episode_malformed", s);
  if (limits.num_actions > 0) {
    for (size_t t = 0; t < e.actions.size(); ++t) {
      if (e.actions[t] < 0 || e.actions[t] >= limits.num_actions) {
        return refuse("episode_action", absl::InvalidArgumentError(absl::StrCat(
            "actions[", t, "] = ", e.actions[t], " outside [0, ", limits.num_actions, ")")));
      }
    }
  }
  // Also refuses NaN and Inf.
  const double cap = kMaxEpisodeValueMagnitude;
  for (absl::Status s : {CheckValues("observations", e.observations, cap),
                         CheckValues("params", e.params, cap), CheckValues("scores", e.scores, cap),
                         CheckValues("rewards", e.rewards, cap)}) {
    if (!s.ok()) return refuse("episode_value", s);
  }
  return absl::OkStatus();
}

}  // namespace mpdqn
