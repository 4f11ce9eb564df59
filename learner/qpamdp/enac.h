// Episodic natural actor-critic (Peters & Schaal 2008) as the reference's QPAMDPAgent uses it:
// N rollouts, each giving a row ψ_j = [Σ_t ∇θ log π(a_t | s_t), φ0(s_0)] and its return R_j; the
// gradient is the first |θ| entries of pinv(Ψ)·R (the minimum-norm least-squares solution,
// which also covers fewer rollouts than unknowns: HFO's 25 rollouts for 56 unknowns).
#pragma once

#include <vector>

#include "absl/status/statusor.h"

namespace mpdqn::qpamdp {

// x = pinv(A)·b for A (rows × cols, row-major), with NumPy's pinv cutoff: singular values at
// most 1e-15 × the largest count as zero. One-sided Jacobi SVD in double.
absl::StatusOr<std::vector<double>> PseudoInverseSolve(const std::vector<double>& a, int rows,
                                                       int cols, const std::vector<double>& b);

// The eNAC gradient: psi is rollouts × (param_size + phi0_size), row-major; returns one per
// rollout. Returns the first param_size entries of pinv(psi)·returns.
absl::StatusOr<std::vector<double>> EnacGradient(const std::vector<double>& psi, int rollouts,
                                                 int param_size, int phi0_size,
                                                 const std::vector<double>& returns);

}  // namespace mpdqn::qpamdp
