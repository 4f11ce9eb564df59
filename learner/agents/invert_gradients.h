// Inverting gradients (Hausknecht & Stone 2016) on a dense buffer, InvertGradients'
// expressions element-wise: δ·(max − v)/(max − min) where δ > 0, δ·(v − min)/(max − min)
// otherwise. delta and values are [rows, width]; low/high are [width]. Used by the dense
// updates of the P-DQN family and PA-DDPG.
#pragma once

#include <cstdint>

namespace mpdqn::learner {

inline void InvertGradientsInPlace(float* delta, const float* values, int64_t rows,
                                   int64_t width, const float* low, const float* high) {
  for (int64_t i = 0; i < rows; ++i) {
    for (int64_t j = 0; j < width; ++j) {
      float& dl = delta[i * width + j];
      const float v = values[i * width + j], range = high[j] - low[j];
      dl = dl > 0.0f ? dl * ((high[j] - v) / range) : dl * ((v - low[j]) / range);
    }
  }
}

}  // namespace mpdqn::learner
