#include "common/options.h"

#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace mpdqn {

const std::string* OptionReader::Find(const std::string& key) {
  used_.insert(key);
  auto it = options_.find(key);
  return it == options_.end() ? nullptr : &it->second;
}

OptionMap OptionReader::Prefixed(const std::string& prefix) {
  OptionMap out;
  for (auto it = options_.lower_bound(prefix);
       it != options_.end() && it->first.compare(0, prefix.size(), prefix) == 0; ++it) {
    used_.insert(it->first);
    resolved_[it->first] = it->second;
    out[it->first.substr(prefix.size())] = it->second;
  }
  return out;
}

absl::StatusOr<bool> OptionReader::Bool(const std::string& key, bool default_value) {
  const std::string* v = Find(key);
  bool out = default_value;
  if (v != nullptr && !absl::SimpleAtob(*v, &out)) {
    return absl::InvalidArgumentError(
        absl::StrCat("option '", key, "': '", *v, "' is not a boolean (true/false)"));
  }
  resolved_[key] = out ? "true" : "false";
  return out;
}

absl::StatusOr<int> OptionReader::Int(const std::string& key, int default_value, int min,
                                      int max) {
  const std::string* v = Find(key);
  int out = default_value;
  if (v != nullptr && !absl::SimpleAtoi(*v, &out)) {
    return absl::InvalidArgumentError(
        absl::StrCat("option '", key, "': '", *v, "' is not an integer"));
  }
  if (out < min || out > max) {
    return absl::InvalidArgumentError(
        absl::StrCat("option '", key, "' = ", out, " is outside [", min, ", ", max, "]"));
  }
  resolved_[key] = absl::StrCat(out);
  return out;
}

absl::StatusOr<double> OptionReader::Double(const std::string& key, double default_value,
                                            double min, double max) {
  const std::string* v = Find(key);
  double out = default_value;
  if (v != nullptr && !absl::SimpleAtod(*v, &out)) {
    return absl::InvalidArgumentError(
        absl::StrCat("option '", key, "': '", *v, "' is not a number"));
  }
  if (!std::isfinite(out) || out < min || out > max) {
    return absl::InvalidArgumentError(
        absl::StrCat("option '", key, "' = ", out, " is outside [", min, ", ", max, "]"));
  }
  resolved_[key] = absl::StrCat(out);
  return out;
}

absl::StatusOr<std::string> OptionReader::String(const std::string& key,
                                                 const std::string& default_value) {
  const std::string* v = Find(key);
  std::string out = v ? *v : default_value;
  resolved_[key] = out;
  return out;
}

absl::Status OptionReader::CheckAllUsed() const {
  std::vector<std::string> unknown;
  for (const auto& [key, value] : options_) {
    if (!used_.count(key)) unknown.push_back(key);
  }
  if (unknown.empty()) return absl::OkStatus();
  std::vector<std::string> known(used_.begin(), used_.end());
  return absl::InvalidArgumentError(absl::StrCat("unknown option(s): ", absl::StrJoin(unknown, ", "),
                                                 " (known: ", absl::StrJoin(known, ", "), ")"));
}

}  // namespace mpdqn
