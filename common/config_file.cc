#include "common/config_file.h"

#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace mpdqn {

absl::StatusOr<OptionMap> ParseConfigText(const std::string& text, const std::string& origin) {
  OptionMap out;
  int line_no = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_no;
    const size_t hash = line.find('#');
    if (hash != absl::string_view::npos) line = line.substr(0, hash);
    line = absl::StripAsciiWhitespace(line);
    if (line.empty()) continue;
    const size_t eq = line.find('=');
    if (eq == absl::string_view::npos) {
      return absl::InvalidArgumentError(
          absl::StrCat(origin, ":", line_no, ": expected 'key = value', got '", line, "'"));
    }
    std::string key(absl::StripAsciiWhitespace(line.substr(0, eq)));
    std::string value(absl::StripAsciiWhitespace(line.substr(eq + 1)));
    if (key.empty()) return absl::InvalidArgumentError(absl::StrCat(origin, ":", line_no, ": empty key"));
    if (out.count(key)) {
      return absl::InvalidArgumentError(absl::StrCat(origin, ":", line_no, ": '", key, "' set twice"));
    }
    out[key] = value;
  }
  return out;
}

absl::StatusOr<OptionMap> LoadConfigFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read config file '", path, "'"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseConfigText(ss.str(), path);
}

absl::Status ApplyOverrides(const std::string& overrides, OptionMap* options) {
  for (absl::string_view item : absl::StrSplit(overrides, ',', absl::SkipWhitespace())) {
    const size_t eq = item.find('=');
    if (eq == absl::string_view::npos) {
      return absl::InvalidArgumentError(absl::StrCat("override '", item, "' is not key=value"));
    }
    (*options)[std::string(absl::StripAsciiWhitespace(item.substr(0, eq)))] =
        std::string(absl::StripAsciiWhitespace(item.substr(eq + 1)));
  }
  return absl::OkStatus();
}

}  // namespace mpdqn
