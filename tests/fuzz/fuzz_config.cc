// Preset files and --set overrides as a user (or a copied, truncated, binary-garbled file)
// supplies them: the text up to a line "--" is parsed as a preset, the rest as overrides; the
// option readers then read the exploration keys and a few typed keys, and the domain named
// by `domain` is created with its `domain.*` options (every option parser of every domain).
// Errors are fine; crashes, hangs and sanitizer reports are not.
#include <cstddef>
#include <cstdint>
#include <string>

#include "absl/strings/match.h"
#include "common/config_file.h"
#include "common/exploration_config.h"
#include "env_server/domains/registry.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 1 << 16) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const size_t cut = text.find("\n--\n");
  const std::string preset = text.substr(0, cut);
  const std::string overrides = cut == std::string::npos ? "" : text.substr(cut + 4);
  auto parsed = mpdqn::ParseConfigText(preset, "fuzz");
  if (!parsed.ok()) return 0;
  mpdqn::OptionMap options = *parsed;
  if (!mpdqn::ApplyOverrides(overrides, &options).ok()) return 0;
  mpdqn::OptionReader reader(options);
  (void)mpdqn::ExplorationConfigFrom(reader);
  (void)reader.Int("episodes", 2000, 1, 1 << 30);
  (void)reader.Double("gamma", 0.99, 0.0, 1.0);
  (void)reader.Bool("free_running", false);
  mpdqn::OptionMap domain_options;
  for (const auto& [key, value] : options) {
    if (absl::StartsWith(key, "domain.")) domain_options[key.substr(7)] = value;
  }
  auto domain_name = reader.String("domain", "platform");
  if (domain_name.ok()) {
    auto domain = mpdqn::domains::DomainRegistry::Global().Create(*domain_name, domain_options);
    if (domain.ok()) {
      std::vector<double> obs((*domain)->spec().observation_size());
      (*domain)->Seed(1);
      (*domain)->Reset(obs.data());
    }
  }
  (void)reader.CheckAllUsed();
  return 0;
}
