#include "learner/qpamdp/enac.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace mpdqn::qpamdp {

namespace {

// One-sided Jacobi (Hestenes) on M (m × n, m ≥ n, row-major): rotates column pairs until all
// columns are orthogonal, M·V = W. Returns false if the sweeps do not converge.
bool Jacobi(std::vector<double>* w, int m, int n, std::vector<double>* v) {
  v->assign(static_cast<size_t>(n) * n, 0.0);
  for (int j = 0; j < n; ++j) (*v)[static_cast<size_t>(j) * n + j] = 1.0;
  auto W = [&](int r, int c) -> double& { return (*w)[static_cast<size_t>(r) * n + c]; };
  auto V = [&](int r, int c) -> double& { return (*v)[static_cast<size_t>(r) * n + c]; };
  // Columns count as orthogonal below the rounding of their dot product; a column this small
  // against the whole matrix is numerically zero (rank deficiency) and is not rotated.
  const double tol = std::max(1e-15, m * 2.220446049250313e-16);
  double frobenius = 0.0;
  for (double x : *w) frobenius += x * x;
  const double negligible = 1e-30 * frobenius;
  constexpr int kMaxSweeps = 100;
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < n - 1; ++p) {
      for (int q = p + 1; q < n; ++q) {
        double alpha = 0.0, beta = 0.0, gamma = 0.0;
        for (int r = 0; r < m; ++r) {
          alpha += W(r, p) * W(r, p);
          beta += W(r, q) * W(r, q);
          gamma += W(r, p) * W(r, q);
        }
        if (alpha <= negligible || beta <= negligible ||
            std::abs(gamma) <= tol * std::sqrt(alpha * beta)) {
          continue;
        }
        rotated = true;
        const double zeta = (beta - alpha) / (2.0 * gamma);
        const double t =
            (zeta >= 0 ? 1.0 : -1.0) / (std::abs(zeta) + std::sqrt(1.0 + zeta * zeta));
        const double c = 1.0 / std::sqrt(1.0 + t * t), s = c * t;
        for (int r = 0; r < m; ++r) {
          const double wp = W(r, p), wq = W(r, q);
          W(r, p) = c * wp - s * wq;
          W(r, q) = s * wp + c * wq;
        }
        for (int r = 0; r < n; ++r) {
          const double vp = V(r, p), vq = V(r, q);
          V(r, p) = c * vp - s * vq;
          V(r, q) = s * vp + c * vq;
        }
      }
    }
    if (!rotated) return true;
  }
  return false;
}

}  // namespace

absl::StatusOr<std::vector<double>> PseudoInverseSolve(const std::vector<double>& a, int rows,
                                                       int cols, const std::vector<double>& b) {
  if (rows < 1 || cols < 1 || a.size() != static_cast<size_t>(rows) * cols ||
      b.size() != static_cast<size_t>(rows)) {
    return absl::InvalidArgumentError("PseudoInverseSolve: inconsistent sizes");
  }
  for (double v : a) {
    if (!std::isfinite(v)) return absl::InvalidArgumentError("PseudoInverseSolve: non-finite matrix");
  }
  for (double v : b) {
    if (!std::isfinite(v)) return absl::InvalidArgumentError("PseudoInverseSolve: non-finite vector");
  }
  // Tall: M = A = W·Vᵀ (W = UΣ), x = Σ_j V_j (W_jᵀ b) / σ_j². Wide: M = Aᵀ = W·Vᵀ, so
  // A = V·Wᵀ and x = Σ_j W_j (V_jᵀ b) / σ_j².
  const bool tall = rows >= cols;
  const int m = tall ? rows : cols, n = tall ? cols : rows;
  std::vector<double> w(static_cast<size_t>(m) * n), v;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double x = a[static_cast<size_t>(r) * cols + c];
      if (tall) {
        w[static_cast<size_t>(r) * n + c] = x;
      } else {
        w[static_cast<size_t>(c) * n + r] = x;
      }
    }
  }
  if (!Jacobi(&w, m, n, &v)) return absl::InternalError("PseudoInverseSolve: SVD did not converge");
  std::vector<double> sq(n, 0.0);
  for (int j = 0; j < n; ++j) {
    for (int r = 0; r < m; ++r) sq[j] += w[static_cast<size_t>(r) * n + j] * w[static_cast<size_t>(r) * n + j];
  }
  double top = 0.0;
  for (double s : sq) top = std::max(top, std::sqrt(s));
  const double cutoff = 1e-15 * top;  // NumPy's pinv rcond
  std::vector<double> x(cols, 0.0);
  for (int j = 0; j < n; ++j) {
    if (!(std::sqrt(sq[j]) > cutoff)) continue;
    if (tall) {
      double wb = 0.0;
      for (int r = 0; r < rows; ++r) wb += w[static_cast<size_t>(r) * n + j] * b[r];
      for (int i = 0; i < cols; ++i) x[i] += v[static_cast<size_t>(i) * n + j] * wb / sq[j];
    } else {
      double vb = 0.0;
      for (int r = 0; r < rows; ++r) vb += v[static_cast<size_t>(r) * n + j] * b[r];
      for (int i = 0; i < cols; ++i) x[i] += w[static_cast<size_t>(i) * n + j] * vb / sq[j];
    }
  }
  return x;
}

absl::StatusOr<std::vector<double>> EnacGradient(const std::vector<double>& psi, int rollouts,
                                                 int param_size, int phi0_size,
                                                 const std::vector<double>& returns) {
  if (param_size < 1 || phi0_size < 1) {
    return absl::InvalidArgumentError("EnacGradient: empty parameter or φ0 block");
  }
  absl::StatusOr<std::vector<double>> x =
      PseudoInverseSolve(psi, rollouts, param_size + phi0_size, returns);
  if (!x.ok()) return x.status();
  x->resize(param_size);
  return x;
}

}  // namespace mpdqn::qpamdp
