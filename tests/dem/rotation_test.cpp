// The clump integrator's step rotation: the series branch must be the exact exp map.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rotation.hpp"

namespace {

// Against Eigen's angle-axis quaternion (libm sin/cos) over step angles from 1e-9 to 0.3 rad,
// both sides of the series' 0.01 rad limit: equal to round-off, and a unit quaternion.
TEST(Rotation, StepQuaternionIsTheExpMap) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> nd(0.0, 1.0);
  int series = 0;
  for (double angle = 1e-9; angle < 0.3; angle *= 1.07) {
    for (int k = 0; k < 20; ++k) {
      Eigen::Vector3d axis(nd(rng), nd(rng), nd(rng));
      axis.normalize();
      const Eigen::Vector3d theta = angle * axis;
      const Eigen::Quaterniond q = pb::dem::rotation_quaternion(theta);
      const Eigen::Quaterniond ref(Eigen::AngleAxisd(angle, axis));
      EXPECT_LT((q.coeffs() - ref.coeffs()).cwiseAbs().maxCoeff(), 4e-16) << "angle " << angle;
      EXPECT_NEAR(q.norm(), 1.0, 4e-16) << "angle " << angle;
      series += angle < 0.01;
    }
  }
  EXPECT_GT(series, 1000);  // most samples are on the series branch, as in a run
  EXPECT_EQ(pb::dem::rotation_quaternion(Eigen::Vector3d::Zero()).coeffs(), Eigen::Quaterniond::Identity().coeffs());
}

}  // namespace
