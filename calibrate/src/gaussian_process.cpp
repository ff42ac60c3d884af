#include "pb/calibrate/gaussian_process.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>

namespace pb::calibrate {

double GaussianProcess::kernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  return sf2_ * std::exp(-0.5 * ((a - b).array() / ell_.array()).square().sum());
}

namespace {

/// Kernel matrix with noise for hyperparameters θ on standardised values.
Eigen::MatrixXd kernel_matrix(const Eigen::MatrixXd& X, const Eigen::VectorXd& noise, const std::vector<double>& th, int d) {
  const int n = static_cast<int>(X.rows());
  Eigen::ArrayXd ell(d);
  for (int k = 0; k < d; ++k) ell[k] = std::exp(th[k]);
  const double sf2 = std::exp(2 * th[d]), sn2 = std::exp(2 * th[d + 1]);
  Eigen::MatrixXd K(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      const double v = sf2 * std::exp(-0.5 * ((X.row(i) - X.row(j)).array().transpose() / ell).square().sum());
      K(i, j) = K(j, i) = v;
    }
  K.diagonal().array() += noise.array() + sn2 + 1e-10 * sf2;
  return K;
}

}  // namespace

double GaussianProcess::nll(const std::vector<double>& th) const {
  const Eigen::MatrixXd K = kernel_matrix(X_, noise_, th, d_);
  const Eigen::LLT<Eigen::MatrixXd> llt(K);
  if (llt.info() != Eigen::Success) return 1e30;
  const Eigen::VectorXd a = llt.solve(y_);
  const double logdet = 2 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  return 0.5 * y_.dot(a) + 0.5 * logdet + 0.5 * n_ * std::log(2 * std::numbers::pi);  // eq. 2.30
}

void GaussianProcess::factor(const std::vector<double>& th) {
  ell_.resize(d_);
  for (int k = 0; k < d_; ++k) ell_[k] = std::exp(th[k]);
  sf2_ = std::exp(2 * th[d_]);
  sn2_ = std::exp(2 * th[d_ + 1]);
  llt_.compute(kernel_matrix(X_, noise_, th, d_));
  alpha_ = llt_.solve(y_);
}

void GaussianProcess::fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& noise_var,
                          unsigned long seed) {
  n_ = static_cast<int>(X.rows());
  d_ = static_cast<int>(X.cols());
  X_ = X;
  // Standardise the values (the noise with them), so the priors below are scale-free.
  mean_ = y.mean();
  const double var = n_ > 1 ? (y.array() - mean_).square().sum() / (n_ - 1) : 0.0;
  scale_ = var > 0 ? std::sqrt(var) : std::max(1e-12, std::abs(mean_) * 1e-3 + 1e-12);
  y_ = (y.array() - mean_) / scale_;
  noise_ = noise_var / (scale_ * scale_);
  // θ = (log ℓ, log σ_f, log σ_n): ℓ in [0.03, 10] of the unit cube, σ_f in [0.1, 10], the
  // extra noise σ_n in [1e-4, 1] of the values' spread.
  const int m = d_ + 2;
  std::vector<double> lo(m), hi(m), best(m);
  for (int k = 0; k < d_; ++k) lo[k] = std::log(0.03), hi[k] = std::log(10.0);
  lo[d_] = std::log(0.1), hi[d_] = std::log(10.0);
  lo[d_ + 1] = std::log(1e-4), hi[d_ + 1] = 0.0;
  double best_f = std::numeric_limits<double>::infinity();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int start = 0; start < 4; ++start) {
    std::vector<double> th(m);
    for (int k = 0; k < m; ++k) th[k] = start == 0 ? (k < d_ ? std::log(0.3) : k == d_ ? 0.0 : std::log(1e-2))
                                                   : lo[k] + u(rng) * (hi[k] - lo[k]);
    nlopt::opt opt(nlopt::LN_BOBYQA, m);
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_maxeval(300);
    opt.set_xtol_rel(1e-4);
    opt.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* self) {
          return static_cast<const GaussianProcess*>(self)->nll(x);
        },
        this);
    double f = 0;
    try {
      opt.optimize(th, f);
    } catch (const std::exception&) {
      f = nll(th);
    }
    if (f < best_f) best_f = f, best = th;
  }
  factor(best);
}

Prediction GaussianProcess::predict(const Eigen::VectorXd& x) const {
  Eigen::VectorXd k(n_);
  for (int i = 0; i < n_; ++i) k[i] = kernel(X_.row(i).transpose(), x);
  const Eigen::VectorXd v = llt_.matrixL().solve(k);
  const double var = std::max(0.0, sf2_ - v.squaredNorm());  // eq. 2.26
  return {mean_ + scale_ * k.dot(alpha_), scale_ * std::sqrt(var)};
}

Eigen::VectorXd GaussianProcess::gradient(const Eigen::VectorXd& x) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(d_);
  for (int i = 0; i < n_; ++i) {
    const Eigen::VectorXd xi = X_.row(i).transpose();
    const double k = kernel(xi, x);
    g += alpha_[i] * k * ((xi - x).array() / ell_.array().square()).matrix();
  }
  return scale_ * g;
}

std::vector<Eigen::VectorXd> latin_hypercube(int n, int d, unsigned long seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::VectorXd> pts(n, Eigen::VectorXd(d));
  std::vector<int> perm(n);
  for (int k = 0; k < d; ++k) {
    std::iota(perm.begin(), perm.end(), 0);
    for (int i = n - 1; i > 0; --i) std::swap(perm[i], perm[std::uniform_int_distribution<int>(0, i)(rng)]);
    for (int i = 0; i < n; ++i) pts[i][k] = (perm[i] + u(rng)) / n;
  }
  return pts;
}

}  // namespace pb::calibrate
