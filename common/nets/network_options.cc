#include "common/nets/network_options.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "common/status.h"

namespace mpdqn::nets {
namespace {

absl::StatusOr<std::vector<int64_t>> Layers(OptionReader& r, const std::string& key,
                                            const std::string& def) {
  MPDQN_ASSIGN_OR_RETURN(std::string text, r.String(key, def));
  std::vector<int64_t> out;
  for (absl::string_view part : absl::StrSplit(text, ',', absl::SkipWhitespace())) {
    int64_t v = 0;
    if (!absl::SimpleAtoi(part, &v) || v <= 0) {
      return absl::InvalidArgumentError(absl::StrCat("option '", key, "': '", text,
                                                     "' is not a list of positive sizes"));
    }
    out.push_back(v);
  }
  return out;
}

absl::StatusOr<Activation> ActivationOf(OptionReader& r, const std::string& key) {
  MPDQN_ASSIGN_OR_RETURN(std::string a, r.String(key, "relu"));
  auto parsed = ParseActivation(a);
  if (!parsed.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("option '", key, "': ", parsed.status().message()));
  }
  return *parsed;
}

}  // namespace

absl::StatusOr<NetworkConfig> NetworkConfigFrom(OptionReader& r, int64_t state_size,
                                                std::vector<int64_t> param_sizes) {
  NetworkConfig c;
  MPDQN_ASSIGN_OR_RETURN(std::string algorithm, r.String("algorithm", "mpdqn"));
  if (algorithm == "qpamdp") {
    return absl::InvalidArgumentError(
        "option 'algorithm': qpamdp learns on-policy without networks or a replay memory and "
        "runs in mpdqn-train only (single process; docs/architecture.md, \"Q-PAMDP\")");
  }
  MPDQN_ASSIGN_OR_RETURN(c.algorithm, ParseAlgorithm(algorithm));
  c.state_size = state_size;
  c.param_sizes = std::move(param_sizes);
  MPDQN_ASSIGN_OR_RETURN(c.q_hidden, Layers(r, "q_hidden", "128"));
  MPDQN_ASSIGN_OR_RETURN(c.actor_hidden, Layers(r, "actor_hidden", "128"));
  MPDQN_ASSIGN_OR_RETURN(c.q_activation, ActivationOf(r, "q_activation"));
  MPDQN_ASSIGN_OR_RETURN(c.actor_activation, ActivationOf(r, "actor_activation"));
  MPDQN_ASSIGN_OR_RETURN(c.q_output_std, r.Double("q_output_std", -1.0, -1.0, 10.0));
  MPDQN_ASSIGN_OR_RETURN(c.actor_output_std, r.Double("actor_output_std", 1e-4, -1.0, 10.0));
  MPDQN_ASSIGN_OR_RETURN(std::string init, r.String("passthrough_init", "zero"));
  MPDQN_RETURN_IF_ERROR(SetPassthroughInit(init, &c));
  MPDQN_RETURN_IF_ERROR(c.Validate());
  return c;
}

absl::Status SetPassthroughInit(const std::string& name, NetworkConfig* c) {
  const int64_t s = c->state_size, p = c->param_size();
  c->passthrough_weight.assign(s * p, 0.0f);
  c->passthrough_bias.assign(p, 0.0f);
  if (name == "zero") return absl::OkStatus();
  if (name == "platform") {
    if (s != 9 || p != 3) return absl::InvalidArgumentError("platform passthrough needs S=9, P=3");
    // run 3, hop 10, leap 400 mapped to [-1, 1] in float32 (platform.md §9).
    c->passthrough_bias = {-0.80000001192092896f, -0.97222220897674561f, 0.86046516895294189f};
    return absl::OkStatus();
  }
  if (name == "goal") {
    if (s != 17 || p != 4) return absl::InvalidArgumentError("goal passthrough needs S=17, P=4");
    auto w = [&](int row, int col, float v) { c->passthrough_weight[row * s + col] = v; };
    w(0, 10, 0.5f);
    w(0, 14, 0.0625f);
    w(1, 11, 0.83333331346511841f);
    w(1, 15, 0.1111111119389534f);
    c->passthrough_bias = {-0.375f, 0.0f, 0.85734665393829346f, -0.85734665393829346f};
    return absl::OkStatus();
  }
  return absl::InvalidArgumentError(
      absl::StrCat("passthrough_init '", name, "' is not zero, platform or goal"));
}

}  // namespace mpdqn::nets
