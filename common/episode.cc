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
// OK unless one of v[0..n) is not finite or has a magnitude above `max_abs`; the error names
// `field[first + i]`, the value's index in the whole episode array.
template <typename T>
absl::Status CheckValues(const char* field, const T* v, size_t n, size_t first, double max_abs) {
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) {
      return absl::InvalidArgumentError(absl::StrCat(field, "[", first + i, "] is ", v[i]));
    }
    if (std::fabs(static_cast<double>(v[i])) > max_abs) {
      return absl::InvalidArgumentError(absl::StrCat(field, "[", first + i, "] = ", v[i],
                                                     ": magnitude above ", max_abs));
    }
  }
  return absl::OkStatus();
}

template <typename T>
absl::Status CheckValues(const char* field, const std::vector<T>& v, double max_abs) {
  return CheckValues(field, v.data(), v.size(), 0, max_abs);
}

absl::Status CheckShape(const Episode& e, const EpisodeLimits& limits) {
  if (e.observation_size == limits.observation_size && e.parameter_size == limits.parameter_size &&
      e.score_size == limits.score_size) {
    return absl::OkStatus();
  }
  return absl::InvalidArgumentError(absl::StrCat(
      "episode shape (observation_size ", e.observation_size, ", parameter_size ",
      e.parameter_size, ", score_size ", e.score_size, ") does not match the receiver's (",
      limits.observation_size, ", ", limits.parameter_size, ", ", limits.score_size, ")"));
}

absl::Status CheckAction(const Episode& e, size_t t, const EpisodeLimits& limits) {
  if (limits.num_actions <= 0 || (e.actions[t] >= 0 && e.actions[t] < limits.num_actions)) {
    return absl::OkStatus();
  }
  return absl::InvalidArgumentError(absl::StrCat("actions[", t, "] = ", e.actions[t],
                                                 " outside [0, ", limits.num_actions, ")"));
}
}  // namespace

absl::Status Episode::Validate() const {
  MPDQN_RETURN_IF_ERROR(CheckCounts());
  const double inf = std::numeric_limits<double>::infinity();
  MPDQN_RETURN_IF_ERROR(CheckValues("observations", observations, inf));
  MPDQN_RETURN_IF_ERROR(CheckValues("params", params, inf));
  MPDQN_RETURN_IF_ERROR(CheckValues("scores", scores, inf));
  MPDQN_RETURN_IF_ERROR(CheckValues("rewards", rewards, inf));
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
  if (absl::Status s = CheckShape(e, limits); !s.ok()) return refuse("episode_shape", s);
  if (limits.max_length > 0 && e.actions.size() > static_cast<size_t>(limits.max_length)) {
    return refuse("episode_length", absl::InvalidArgumentError(absl::StrCat(
        "episode of ", e.actions.size(), " transitions exceeds the domain's limit of ",
        limits.max_length)));
  }
  if (absl::Status s = e.CheckCounts(); !s.ok()) return refuse("episode_malformed", s);
  for (size_t t = 0; t < e.actions.size(); ++t) {
    if (absl::Status s = CheckAction(e, t, limits); !s.ok()) return refuse("episode_action", s);
  }
  // Also refuses NaN and Inf.
  const double cap = kMaxEpisodeValueMagnitude;
  for (const absl::Status& s : {CheckValues("observations", e.observations, cap),
                         CheckValues("params", e.params, cap), CheckValues("scores", e.scores, cap),
                         CheckValues("rewards", e.rewards, cap)}) {
    if (!s.ok()) return refuse("episode_value", s);
  }
  return absl::OkStatus();
}

absl::Status ValidateTransition(const Episode& e, int64_t t, const EpisodeLimits& limits) {
  MPDQN_RETURN_IF_ERROR(CheckShape(e, limits));
  const size_t s = e.observation_size, p = e.parameter_size, k = e.score_size;
  const size_t u = static_cast<size_t>(t);
  if (t < 0 || u >= e.actions.size() || e.observations.size() < (u + 2) * s ||
      e.params.size() < (u + 1) * p || e.scores.size() < (u + 1) * k || e.rewards.size() <= u) {
    return absl::InvalidArgumentError(absl::StrCat("transition ", t, " is not in the episode"));
  }
  if (limits.max_length > 0 && t >= limits.max_length) {
    return absl::InvalidArgumentError(absl::StrCat(
        "transition ", t, " is past the domain's limit of ", limits.max_length));
  }
  MPDQN_RETURN_IF_ERROR(CheckAction(e, u, limits));
  const double cap = kMaxEpisodeValueMagnitude;
  MPDQN_RETURN_IF_ERROR(CheckValues("observations", e.observations.data() + u * s, 2 * s, u * s, cap));
  MPDQN_RETURN_IF_ERROR(CheckValues("params", e.params.data() + u * p, p, u * p, cap));
  MPDQN_RETURN_IF_ERROR(CheckValues("scores", e.scores.data() + u * k, k, u * k, cap));
  return CheckValues("rewards", e.rewards.data() + u, 1, u, cap);
}

}  // namespace mpdqn
