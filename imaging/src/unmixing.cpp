#include "pb/imaging/unmixing.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "pb/core/error.hpp"

namespace pb::imaging {
namespace {

/// Every subset of {0..n-1} with 1..max_parts members, smallest first.
std::vector<std::vector<int>> subsets_up_to(int n, int max_parts) {
  std::vector<std::vector<int>> out;
  for (int size = 1; size <= std::min(n, max_parts); ++size)
    for (unsigned mask = 1; mask < (1u << n); ++mask) {
      if (__builtin_popcount(mask) != size) continue;
      std::vector<int> s;
      for (int j = 0; j < n; ++j)
        if (mask & (1u << j)) s.push_back(j);
      out.push_back(std::move(s));
    }
  return out;
}

/// Largest excursion of a sum-to-one fraction outside [0, 1] still taken as compression or
/// sensor error; beyond it the pixel is no mix of the references and the clamped fit is used.
constexpr double kFreeMargin = 0.3;

}  // namespace

Unmixer::Unmixer(const std::vector<Rgb>& references, double mix_gamma, int max_parts) : gamma_(mix_gamma) {
  require(!references.empty() && references.size() <= 16, "unmixing: between 1 and 16 reference colours");
  require(mix_gamma > 0 && std::isfinite(mix_gamma), "unmixing: the mixing gamma must be positive");
  for (Rgb c : references) ref_.push_back(to_space(c));
  const int n = static_cast<int>(ref_.size());
  subsets_ = subsets_up_to(n, std::clamp(max_parts, 1, 3));
  if (max_parts >= 3 && n >= 2 && n <= 4) {
    Eigen::MatrixXd A(3, n - 1);
    for (int k = 0; k + 1 < n; ++k) A.col(k) = ref_[k] - ref_[n - 1];
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(A);
    free_ = cod.rank() == n - 1;
    if (free_) free_solve_ = cod.pseudoInverse();
  }
}

Eigen::Vector3d Unmixer::to_space(Rgb c) const {
  return {std::pow(c.r / 255.0, gamma_), std::pow(c.g / 255.0, gamma_), std::pow(c.b / 255.0, gamma_)};
}

std::array<double, 3> Unmixer::to_lab(const Eigen::Vector3d& v) const {
  auto channel = [&](double x) { return static_cast<std::uint8_t>(std::lround(255 * std::pow(std::clamp(x, 0.0, 1.0), 1 / gamma_))); };
  return srgb_to_lab({channel(v(0)), channel(v(1)), channel(v(2))});
}

Unmixed Unmixer::unmix(Rgb pixel) const {
  const Eigen::Vector3d c = to_space(pixel);
  // The best non-negative mix (fully constrained least squares) by its active sets: on each
  // candidate set the sum-to-one constraint eliminates the last fraction; a set whose solution
  // is non-negative is feasible, and the feasible set with the least residual is the optimum.
  double best_r = std::numeric_limits<double>::infinity();
  std::vector<double> best(ref_.size(), 0.0);
  Eigen::Vector3d best_mix = ref_[0];
  for (const auto& s : subsets_) {
    const int m = static_cast<int>(s.size());
    double f[3] = {1, 0, 0};
    if (m == 2) {  // c ≈ e1 + t (e0 − e1)
      const Eigen::Vector3d a = ref_[s[0]] - ref_[s[1]];
      const double aa = a.squaredNorm();
      if (aa < 1e-12) continue;
      f[0] = a.dot(c - ref_[s[1]]) / aa;
      f[1] = 1 - f[0];
    } else if (m == 3) {  // c ≈ e2 + x (e0 − e2) + y (e1 − e2), by the normal equations
      const Eigen::Vector3d a = ref_[s[0]] - ref_[s[2]], b = ref_[s[1]] - ref_[s[2]], d = c - ref_[s[2]];
      Eigen::Matrix2d N;
      N << a.dot(a), a.dot(b), a.dot(b), b.dot(b);
      if (std::abs(N.determinant()) < 1e-12 * N.squaredNorm()) continue;
      const Eigen::Vector2d x = N.inverse() * Eigen::Vector2d(a.dot(d), b.dot(d));
      f[0] = x(0), f[1] = x(1), f[2] = 1 - x(0) - x(1);
    }
    if (f[0] < -1e-9 || f[1] < -1e-9 || f[2] < -1e-9) continue;
    Eigen::Vector3d mix = Eigen::Vector3d::Zero();
    for (int k = 0; k < m; ++k) mix += f[k] * ref_[s[k]];
    const double r = (mix - c).norm();
    if (r < best_r - 1e-9) {  // a larger set must fit better: it can always match a smaller one
      best_r = r;
      best_mix = mix;
      std::fill(best.begin(), best.end(), 0.0);
      for (int k = 0; k < m; ++k) best[s[k]] = std::clamp(f[k], 0.0, 1.0);
    }
  }
  Unmixed u;
  u.delta_e = delta_e(to_lab(best_mix), srgb_to_lab(pixel));
  u.fraction = best;
  // Where the references determine the mix, keep the sum-to-one solution without clamping:
  // JPEG and sensor errors are zero-mean and cancel over a bin, whereas clamping them at 0
  // adds a positive bias to every material absent from a pixel (most of all the minor one).
  if (free_) {
    const int n = static_cast<int>(ref_.size());
    const Eigen::VectorXd x = free_solve_ * (c - ref_[n - 1]);
    std::vector<double> f(x.data(), x.data() + n - 1);
    f.push_back(1 - x.sum());
    if (std::all_of(f.begin(), f.end(), [](double v) { return v >= -1e-9; })) {  // feasible: the optimum itself
      Eigen::Vector3d mix = Eigen::Vector3d::Zero();
      for (int k = 0; k < n; ++k) mix += f[k] * ref_[k];
      u.delta_e = std::min(u.delta_e, delta_e(to_lab(mix), srgb_to_lab(pixel)));
    }
    if (std::all_of(f.begin(), f.end(), [](double v) { return v > -kFreeMargin && v < 1 + kFreeMargin; }))
      u.fraction = std::move(f);
  }
  return u;
}

}  // namespace pb::imaging
