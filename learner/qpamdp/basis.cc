#include "learner/qpamdp/basis.h"

#include <cmath>
#include <complex>

#include "absl/strings/str_cat.h"
#include "common/status.h"

namespace mpdqn::qpamdp {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxTerms = 1 << 22;

absl::Status CheckBounds(const std::vector<int>& index, const std::vector<double>& low,
                         const std::vector<double>& high) {
  if (index.empty()) return absl::InvalidArgumentError("a Fourier basis needs variables");
  if (low.size() != index.size() || high.size() != index.size()) {
    return absl::InvalidArgumentError("Fourier basis: one bound pair per variable");
  }
  for (size_t i = 0; i < index.size(); ++i) {
    if (index[i] < 0) return absl::InvalidArgumentError("Fourier basis: negative variable index");
    if (!(high[i] > low[i]) || !std::isfinite(high[i] - low[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat("Fourier basis: variable ", index[i], " has no finite range"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<FourierBasis> FourierBasis::Full(std::vector<int> index, std::vector<double> low,
                                                std::vector<double> high, int order) {
  MPDQN_RETURN_IF_ERROR(CheckBounds(index, low, high));
  if (order < 0 || order > 63) return absl::InvalidArgumentError("Fourier order must be in [0, 63]");
  double terms = std::pow(order + 1.0, static_cast<double>(index.size()));
  if (terms > kMaxTerms) {
    return absl::InvalidArgumentError(absl::StrCat("Fourier basis of order ", order, " over ",
                                                   index.size(), " variables has ", terms,
                                                   " terms (at most ", kMaxTerms, ")"));
  }
  FourierBasis b;
  b.index_ = std::move(index);
  b.low_ = std::move(low);
  for (size_t i = 0; i < high.size(); ++i) b.range_.push_back(high[i] - b.low_[i]);
  b.order_ = order;
  b.size_ = static_cast<int>(terms);
  // shrink = ‖k‖ over the product order, built as the features are.
  std::vector<double> sq = {0.0};
  for (size_t v = 0; v < b.index_.size(); ++v) {
    std::vector<double> next;
    next.reserve(sq.size() * (order + 1));
    for (double s : sq) {
      for (int k = 0; k <= order; ++k) next.push_back(s + static_cast<double>(k) * k);
    }
    sq = std::move(next);
  }
  b.shrink_.resize(sq.size());
  for (size_t i = 0; i < sq.size(); ++i) b.shrink_[i] = sq[i] == 0.0 ? 1.0 : std::sqrt(sq[i]);
  return b;
}

absl::StatusOr<FourierBasis> FourierBasis::GoalCustom(std::vector<int> index,
                                                      std::vector<double> low,
                                                      std::vector<double> high) {
  MPDQN_RETURN_IF_ERROR(CheckBounds(index, low, high));
  constexpr int kVars = 14, kDim = 7;
  if (index.size() != kVars) {
    return absl::InvalidArgumentError("the Goal Fourier basis takes exactly 14 variables");
  }
  FourierBasis b;
  b.index_ = std::move(index);
  b.low_ = std::move(low);
  for (size_t i = 0; i < high.size(); ++i) b.range_.push_back(high[i] - b.low_[i]);
  auto skipped = [](int depth) {
    return depth == 3 || depth == 4 || depth == 7 || depth == 8 || depth == 12 || depth == 13;
  };
  std::vector<double> vec(kVars, 0.0);
  // __generate_coefficients, depth first.
  auto generate = [&](auto&& self, std::vector<double> v, int depth, int count) -> void {
    if (depth == kVars || count == 2) {
      b.coefficients_.insert(b.coefficients_.end(), v.begin(), v.end());
      return;
    }
    if (skipped(depth)) {
      self(self, v, depth + 1, count);
      return;
    }
    for (int j = 0; j < kDim; ++j) {
      std::vector<double> w = v;
      w[depth] = kPi * j;
      self(self, std::move(w), depth + 1, count + (j > 0 ? 1 : 0));
    }
  };
  generate(generate, vec, 0, 0);
  b.size_ = static_cast<int>(b.coefficients_.size() / kVars);
  b.shrink_.assign(b.size_, 1.0);
  for (int i = 1; i < b.size_; ++i) {
    double s = 0.0;
    for (int j = 0; j < kVars; ++j) s += b.coefficients_[i * kVars + j] * b.coefficients_[i * kVars + j];
    b.shrink_[i] = std::sqrt(s);
  }
  return b;
}

std::vector<double> FourierBasis::Coefficients() const {
  if (!coefficients_.empty()) return coefficients_;
  const int n = num_variables();
  std::vector<double> c(static_cast<size_t>(size_) * n);
  for (int i = 0; i < size_; ++i) {
    int rest = i;
    for (int v = n - 1; v >= 0; --v) {
      c[static_cast<size_t>(i) * n + v] = kPi * (rest % (order_ + 1));
      rest /= order_ + 1;
    }
  }
  return c;
}

void FourierBasis::Scale(const float* observation, double* x) const {
  for (size_t v = 0; v < index_.size(); ++v) {
    x[v] = (static_cast<double>(observation[index_[v]]) - low_[v]) / range_[v];
  }
}

void FourierBasis::Compute(const float* observation, double* features) const {
  const int n = num_variables();
  double x[64];
  std::vector<double> big;
  double* xs = x;
  if (n > 64) {
    big.resize(n);
    xs = big.data();
  }
  Scale(observation, xs);
  if (coefficients_.empty()) {
    // cos(π k·x) = Re Π_v exp(iπ k_v x_v), built variable by variable in product order.
    thread_local std::vector<std::complex<double>> z;
    z.resize(static_cast<size_t>(size_));
    z[0] = 1.0;
    size_t filled = 1;
    std::complex<double> powers[64];
    for (int v = 0; v < n; ++v) {
      for (int k = 0; k <= order_; ++k) powers[k] = std::polar(1.0, kPi * k * xs[v]);
      // Expand in place from the back: entry i·(o+1) + k = z[i]·powers[k].
      for (size_t i = filled; i-- > 0;) {
        const std::complex<double> base = z[i];
        for (int k = order_; k >= 0; --k) z[i * (order_ + 1) + k] = base * powers[k];
      }
      filled *= order_ + 1;
    }
    for (int i = 0; i < size_; ++i) features[i] = z[i].real();
    return;
  }
  for (int i = 0; i < size_; ++i) {
    const double* c = &coefficients_[static_cast<size_t>(i) * n];
    double dot = 0.0;
    for (int v = 0; v < n; ++v) dot += c[v] * xs[v];
    features[i] = std::cos(dot);
  }
}

}  // namespace mpdqn::qpamdp
