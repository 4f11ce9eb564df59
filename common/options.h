// String-keyed options (as they arrive over the wire or from flags), read into typed values
// with clear errors; a reader reports keys nobody asked for, so typos never pass silently.
#pragma once

#include <map>
#include <set>
#include <string>

#include "absl/status/statusor.h"

namespace mpdqn {

using OptionMap = std::map<std::string, std::string>;

class OptionReader {
 public:
  explicit OptionReader(const OptionMap& options) : options_(options) {}

  absl::StatusOr<bool> Bool(const std::string& key, bool default_value);
  absl::StatusOr<int> Int(const std::string& key, int default_value, int min, int max);
  absl::StatusOr<double> Double(const std::string& key, double default_value, double min,
                                double max);
  absl::StatusOr<std::string> String(const std::string& key, const std::string& default_value);
  // Every option whose key starts with `prefix`, prefix removed (e.g. "domain." for a domain's
  // own options); all of them count as read.
  OptionMap Prefixed(const std::string& prefix);

  // InvalidArgument naming every key that no accessor has read.
  absl::Status CheckAllUsed() const;

  // The options with defaults filled in for every key read so far.
  const OptionMap& resolved() const { return resolved_; }

 private:
  const std::string* Find(const std::string& key);

  const OptionMap& options_;
  std::set<std::string> used_;
  OptionMap resolved_;
};

}  // namespace mpdqn
