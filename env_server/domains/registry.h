// The domain registry: factories keyed by versioned id ("platform-v1"), plus unversioned
// aliases ("platform") that name the newest version. Built-in domains are registered once,
// explicitly (no static-initialiser tricks that a static library would drop).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "env_server/domains/domain.h"

namespace mpdqn::domains {

using DomainFactory = std::function<absl::StatusOr<std::unique_ptr<Domain>>(const OptionMap&)>;

class DomainRegistry {
 public:
  // The registry holding every built-in domain.
  static const DomainRegistry& Global();

  void Register(const std::string& id, DomainFactory factory);
  void Alias(const std::string& alias, const std::string& id);

  // NotFound for an unknown id (listing the known ones); InvalidArgument for bad options.
  absl::StatusOr<std::unique_ptr<Domain>> Create(const std::string& id,
                                                 const OptionMap& options = {}) const;
  // Versioned ids, sorted.
  std::vector<std::string> ids() const;

 private:
  std::map<std::string, DomainFactory> factories_;
  std::map<std::string, std::string> aliases_;
};

}  // namespace mpdqn::domains
