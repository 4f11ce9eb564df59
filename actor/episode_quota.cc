#include "actor/episode_quota.h"

#include <algorithm>
#include <cstddef>

namespace mpdqn::actor {

EpisodeQuota EpisodeQuota::PerEnvironment(int num_envs, int64_t n) {
  std::vector<int64_t> per_env(static_cast<size_t>(std::max(num_envs, 1)));
  const int64_t e = static_cast<int64_t>(per_env.size());
  for (int64_t i = 0; i < e; ++i) per_env[i] = n / e + (i < n % e);
  return EpisodeQuota(n, std::move(per_env));
}

bool EpisodeQuota::Take(int env) {
  if (left_ == 0) return false;
  if (!per_env_.empty()) {
    if (env < 0 || static_cast<size_t>(env) >= per_env_.size() || per_env_[env] == 0) {
      return false;
    }
    --per_env_[env];
  }
  if (left_ > 0) --left_;
  ++taken_;
  return true;
}

}  // namespace mpdqn::actor
