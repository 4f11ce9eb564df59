// Q-PAMDP's feature bases (the reference's agents/basis/ and common/goal_domain.py), torch-free.
// A FourierBasis maps the selected observation variables, scaled to [0, 1] by their bounds
// (x = (s − low) / (high − low)), to φ_i = cos(c_i · x); `shrink` holds the per-feature step
// size divisors of the Sarsa(λ) update.
#pragma once

#include <vector>

#include "absl/status/statusor.h"

namespace mpdqn::qpamdp {

class FourierBasis {
 public:
  // FourierBasis(nvars, low, high, order): every c = π·k with k ∈ {0..order}^n, in
  // itertools.product order (the last variable varies fastest); shrink = ‖k‖ (1 for k = 0).
  // `index` selects the observation variables, `low`/`high` are their bounds.
  static absl::StatusOr<FourierBasis> Full(std::vector<int> index, std::vector<double> low,
                                           std::vector<double> high, int order);
  // CustomFourierBasis of common/goal_domain.py (Goal, 14 variables): c = π·k with k_j ∈ {0..6},
  // at most two non-zero k_j, none on the variables 3, 4, 7, 8, 12, 13; in the order of its
  // depth-first generation; shrink = ‖c‖ (π included, as the reference), 1 for c = 0.
  static absl::StatusOr<FourierBasis> GoalCustom(std::vector<int> index, std::vector<double> low,
                                                 std::vector<double> high);

  int size() const { return size_; }
  int num_variables() const { return static_cast<int>(index_.size()); }
  const std::vector<double>& shrink() const { return shrink_; }
  // The coefficient vectors c_i (π included), size() × num_variables(), row-major.
  std::vector<double> Coefficients() const;
  // φ(s) for an observation of at least max(index) + 1 values; writes size() values.
  void Compute(const float* observation, double* features) const;

 private:
  FourierBasis() = default;
  void Scale(const float* observation, double* x) const;

  std::vector<int> index_;
  std::vector<double> low_, range_;
  int size_ = 0;
  int order_ = 0;                      // Full: the product is built variable by variable
  std::vector<double> coefficients_;   // GoalCustom: dense rows (π included)
  std::vector<double> shrink_;
};

// The reference's SimpleBasis with a bias unit over selected variables: [1, s_index...].
class LinearBasis {
 public:
  explicit LinearBasis(std::vector<int> index) : index_(std::move(index)) {}
  int size() const { return static_cast<int>(index_.size()) + 1; }
  void Compute(const float* observation, double* features) const {
    features[0] = 1.0;
    for (size_t i = 0; i < index_.size(); ++i) features[i + 1] = observation[index_[i]];
  }
  const std::vector<int>& index() const { return index_; }

 private:
  std::vector<int> index_;
};

}  // namespace mpdqn::qpamdp
