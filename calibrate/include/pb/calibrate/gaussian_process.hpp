#pragma once
/// Gaussian-process regression (Rasmussen & Williams 2006, Alg. 2.1) with an anisotropic
/// squared-exponential kernel, a constant mean and per-point noise (the replicate spread),
/// its hyperparameters fitted by maximum marginal likelihood with NLopt. Inputs are the unit
/// cube of the calibration parameters.
#include <Eigen/Dense>
#include <vector>

namespace pb::calibrate {

struct Prediction {
  double mean = 0, sd = 0;  ///< of the latent function (without the noise)
};

class GaussianProcess {
 public:
  /// Fits to rows of X (n × d in [0, 1]^d), values y, and each value's noise variance.
  void fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& noise_var, unsigned long seed = 1);
  Prediction predict(const Eigen::VectorXd& x) const;
  /// d mean / d x_k at x (analytic).
  Eigen::VectorXd gradient(const Eigen::VectorXd& x) const;
  bool fitted() const { return n_ > 0; }
  const Eigen::VectorXd& length_scales() const { return ell_; }
  double signal_sd() const { return std::sqrt(sf2_); }

 private:
  double kernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;
  /// Negative log marginal likelihood of log-hyperparameters θ = (log ℓ₁…ℓ_d, log σ_f, log σ_n).
  double nll(const std::vector<double>& theta) const;
  void factor(const std::vector<double>& theta);

  int n_ = 0, d_ = 0;
  Eigen::MatrixXd X_;
  Eigen::VectorXd y_, noise_, ell_, alpha_;
  double mean_ = 0, scale_ = 1, sf2_ = 1, sn2_ = 0;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

/// n points of a Latin hypercube in [0, 1]^d (each axis cut in n strata, one point each).
std::vector<Eigen::VectorXd> latin_hypercube(int n, int d, unsigned long seed);

}  // namespace pb::calibrate
