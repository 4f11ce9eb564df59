// The reference run scripts' wrapper arithmetic shared by every domain: the float32 action
// unscaling of ScaledParameterisedActionWrapper and ScaledStateWrapper's observation scaling.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace mpdqn::domains {

// u = f32(f32(f32(range · f32(q + 1)) / 2) + low), with range = f32(high - low); each step is
// one float32 rounding in this order (platform.md §8, goal.md §10). A finite q so large that
// this overflows float32 saturates at ±FLT_MAX instead of ±inf (found by fuzz_domain_steps:
// HFO's directions are normalised, not clipped, so an infinite one made the observation NaN;
// the reference computes ±inf there). Platform and Goal clip to their bounds afterwards, so
// for them the result is unchanged.
inline float UnscaleParameter(float q, float low, float high) {
  const float range = high - low;
  const float shifted = q + 1.0f;
  const float stretched = range * shifted;
  const float halved = stretched / 2.0f;
  const float u = halved + low;
  if (std::isinf(u) && std::isfinite(q)) {
    return u > 0 ? std::numeric_limits<float>::max() : -std::numeric_limits<float>::max();
  }
  return u;
}

// w = (2·(s − lo)) / den − 1 in double, with lo the float32 lower bound and den = f32(hi − lo)
// (goal.md §9.3; platform.md §6.2 is the case lo = 0, hi = 1).
inline double ScaleFeature(double s, float low, float high) {
  const float den = high - low;
  return (2.0 * (s - static_cast<double>(low))) / static_cast<double>(den) - 1.0;
}

// min(max(v, lo), hi), NumPy's clip.
inline double Clip(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

}  // namespace mpdqn::domains
