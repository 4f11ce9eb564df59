// The domains under hostile but valid-looking actions: byte 0 picks Platform, Goal or HFO,
// byte 1 an option variant, then each step is 1 byte (action) + 4 bytes per parameter (raw
// float32 bits: huge, tiny, negative zero, NaN and Inf included). Every action goes through
// ValidateAction first, as the env server does; what it accepts must step without a crash,
// give a finite reward and observation (inside the declared bounds where they are strict), and
// end within max_episode_steps.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "env_server/domains/registry.h"

#include <cstdio>

#define Require(cond)                                                        \
  do {                                                                       \
    if (!(cond)) {                                                           \
      std::fprintf(stderr, "%s (%s) step %d: %s\n", name, spec.id.c_str(), step, #cond); \
      std::abort();                                                          \
    }                                                                        \
  } while (0)

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  static const char* kDomains[] = {"platform", "goal", "hfo"};
  const char* name = kDomains[data[0] % 3];
  mpdqn::OptionMap options;
  switch (data[1] % 6) {
    case 1: options["scale_actions"] = "false"; break;
    case 2: options["scale_observations"] = "false"; break;
    case 3: if (name[0] == 'h') options["noise"] = "false"; break;
    case 4: if (name[0] == 'h') options["reference_artefacts"] = "false"; break;
    case 5: if (name[0] == 'h') options["features"] = "A"; break;
    default: break;
  }
  if (name[0] == 'h') options.erase("scale_observations");
  auto created = mpdqn::domains::DomainRegistry::Global().Create(name, options);
  if (!created.ok()) return 0;
  mpdqn::domains::Domain& d = **created;
  const mpdqn::domains::DomainSpec& spec = d.spec();
  const int n = spec.observation_size(), p = spec.parameter_size();
  std::vector<double> obs(n);
  std::vector<float> params(p);
  d.Seed(data[1]);
  d.Reset(obs.data());
  int length = 0;
  size_t at = 2;
  for (int step = 0; step < 600 && at + 1 + 4 * static_cast<size_t>(p) <= size; ++step) {
    const int action = data[at] % (spec.num_actions() + 1) - (data[at] >= 250 ? 1 : 0);
    ++at;
    std::memcpy(params.data(), data + at, 4 * static_cast<size_t>(p));
    at += 4 * static_cast<size_t>(p);
    if (!mpdqn::domains::ValidateAction(spec, action, params.data(), p).ok()) continue;
    if (std::getenv("MPDQN_FUZZ_VERBOSE")) {
      std::fprintf(stderr, "step %d: action %d params", step, action);
      for (float x : params) std::fprintf(stderr, " %.9g", x);
      std::fprintf(stderr, "\n");
    }
    const mpdqn::domains::StepOutcome o = d.Step(action, params.data(), obs.data());
    ++length;
    Require(std::isfinite(o.reward));
    for (int j = 0; j < n; ++j) {
      if (!std::isfinite(obs[j]) || (spec.observation_bounds_strict &&
                                     (obs[j] < spec.observation_low[j] - 1e-6 ||
                                      obs[j] > spec.observation_high[j] + 1e-6))) {
        std::fprintf(stderr, "observation %d (%s) = %.17g outside [%g, %g]\n", j,
                     spec.observation_names[j].c_str(), obs[j], spec.observation_low[j],
                     spec.observation_high[j]);
      }
      Require(std::isfinite(obs[j]));
      if (spec.observation_bounds_strict) {
        Require(obs[j] >= spec.observation_low[j] - 1e-6 && obs[j] <= spec.observation_high[j] + 1e-6);
      }
    }
    Require(length <= spec.max_episode_steps);
    if (o.done()) {
      d.Reset(obs.data());
      length = 0;
    }
  }
  return 0;
}
