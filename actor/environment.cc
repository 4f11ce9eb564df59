#include "actor/environment.h"

namespace mpdqn::actor {

v1::OpenSessionRequest OpenRequestFor(const std::string& domain,
                                      const std::map<std::string, std::string>& options,
                                      int num_envs, uint64_t seed) {
  v1::OpenSessionRequest open;
  open.set_domain(domain);
  open.set_num_envs(num_envs);
  open.set_seed(seed);
  for (const auto& [k, v] : options) (*open.mutable_options())[k] = v;
  return open;
}
}  // namespace mpdqn::actor
