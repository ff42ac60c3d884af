// Contact kernels against their closed forms.
#include "pb/dem/contact_law.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace {
using namespace pb::dem;
constexpr double kPi = std::numbers::pi;

PairLaw law(double gamma, double e = 0.5) {
  Material m{"m", 1000.0, 1e7, 0.25};
  Interaction in;
  in.restitution = e;
  in.friction = 0.5;
  in.surface_energy = gamma;
  return make_pair_law(m, m, in);
}

TEST(ContactLaw, EffectiveModuliFollowTheThesis) {
  Material a{"a", 1000, 1e7, 0.25}, b{"b", 1190, 1e8, 0.3};
  const PairLaw p = make_pair_law(a, b, Interaction{});
  const double Ea = a.youngs_modulus(), Eb = b.youngs_modulus();
  EXPECT_NEAR(p.E_star, 1 / ((1 - 0.0625) / Ea + (1 - 0.09) / Eb), 1e-6);
  // 1/G* = Σ (2 − ν)/G (thesis eq. 3.19) = Σ 2(2 − ν)(1 + ν)/E.
  EXPECT_NEAR(p.G_star, 1 / ((2 - 0.25) / 1e7 + (2 - 0.3) / 1e8), 1e-6);
  EXPECT_NEAR(damping_beta(1.0), 0.0, 1e-15);
  EXPECT_NEAR(damping_beta(std::exp(-kPi)), -1 / std::sqrt(2.0), 1e-12);
}

TEST(ContactLaw, HertzForceAndFirstTouch) {
  const PairLaw p = law(0.0);
  ContactHistory h;
  ContactKinematics k{{0, 0, 1}, 1e-6, 2e-4, 1e-6, Eigen::Vector3d::Zero()};
  const auto c = evaluate_contact(p, k, 1e-7, h);
  EXPECT_NEAR(c.force.z(), 4.0 / 3.0 * p.E_star * std::sqrt(2e-4) * std::pow(1e-6, 1.5), 1e-15);
  EXPECT_NEAR(hertz_force(p.E_star, 2e-4, 1e-6), c.force.z(), 1e-15);
  k.delta = 0.0;
  EXPECT_FALSE(evaluate_contact(p, k, 1e-7, h).active);
  k.delta = 1e-15;
  EXPECT_LT(evaluate_contact(p, k, 1e-7, h).force.norm(), 1e-12);  // continuous at first touch
}

TEST(ContactLaw, CoulombCapAndSpringReset) {
  const PairLaw p = law(0.0, 1.0);
  ContactHistory h;
  ContactKinematics k{{0, 0, 1}, 1e-6, 2e-4, 1e-6, Eigen::Vector3d(1.0, 0, 0)};  // fast slip
  const auto c = evaluate_contact(p, k, 1e-4, h);
  const double fn = c.force.z();
  EXPECT_NEAR(std::hypot(c.force.x(), c.force.y()), 0.5 * fn, 1e-12 * fn);
  EXPECT_LT(c.force.x(), 0.0);  // opposes the slip
  // The spring is reset to what the cap can hold.
  EXPECT_NEAR(h.xi.norm() * 8 * p.G_star * std::sqrt(2e-4 * 1e-6), 0.5 * fn, 1e-9 * fn);
}

TEST(ContactLaw, JkrCurveAtSampledPoints) {
  const double gamma = 0.2, R = 2e-4;
  const PairLaw p = law(gamma, 1.0);  // no damping: pure curve
  const double a_c = jkr_break_radius(R, p.E_star, gamma);
  // Force at the break point −1.5πγR*, curve minimum −3πγR*.
  EXPECT_NEAR(jkr_force(a_c, R, p.E_star, gamma) / (-1.5 * kPi * gamma * R), 1.0, 1e-3);
  double fmin = 0;
  for (double a = a_c; a < 20 * a_c; a += a_c * 1e-3) fmin = std::min(fmin, jkr_force(a, R, p.E_star, gamma));
  EXPECT_NEAR(fmin / (-3 * kPi * gamma * R), 1.0, 1e-4);
  // The kernel's normal force follows F(a(δ)) on the stable branch.
  const double a_m = std::pow(0.25 * std::sqrt(4 * kPi * gamma / p.E_star) * R, 2.0 / 3.0);
  for (double a : {1.3 * a_m, 1.5 * a_m, 3 * a_m, 10 * a_m}) {
    const double delta = jkr_overlap(a, R, p.E_star, gamma);
    ASSERT_GT(delta, jkr_break_overlap(R, p.E_star, gamma));
    EXPECT_NEAR(jkr_contact_radius(delta, R, p.E_star, gamma) / a, 1.0, 1e-9);
    ContactHistory h;
    h.bonded = true;
    ContactKinematics k{{0, 0, 1}, delta, R, 1e-6, Eigen::Vector3d::Zero()};
    const auto c = evaluate_contact(p, k, 1e-7, h);
    ASSERT_TRUE(c.active);
    EXPECT_NEAR(c.force.z(), jkr_force(a, R, p.E_star, gamma), 1e-9 * kPi * gamma * R);
  }
  // Attraction is kept down to δ_c, then the bond breaks; unbonded gaps attract nothing.
  const double dc = jkr_break_overlap(R, p.E_star, gamma);
  ContactHistory h;
  h.bonded = true;
  ContactKinematics k{{0, 0, 1}, 0.99 * dc, R, 1e-6, Eigen::Vector3d::Zero()};
  EXPECT_TRUE(evaluate_contact(p, k, 1e-7, h).active);
  k.delta = 1.01 * dc;
  EXPECT_FALSE(evaluate_contact(p, k, 1e-7, h).active);
  EXPECT_FALSE(h.bonded);
  k.delta = 0.5 * dc;
  EXPECT_FALSE(evaluate_contact(p, k, 1e-7, h).active);
}

TEST(ContactLaw, RollingTorqueOpposesSpin) {
  const Eigen::Vector3d w(0, 3, 0);
  const auto t = rolling_torque(0.05, 2.0, 1e-3, spin_direction(w));
  EXPECT_NEAR(t.y(), -0.05 * 2.0 * 1e-3, 1e-18);
  EXPECT_NEAR(t.x(), 0.0, 1e-30);
  EXPECT_NEAR(rolling_torque(0.05, 2.0, 1e-3, spin_direction(w), 4e-10).y(), -2e-5, 1e-18);  // capped at √4e-10
  EXPECT_EQ(rolling_torque(0.05, 2.0, 1e-3, spin_direction(Eigen::Vector3d::Zero())), Eigen::Vector3d::Zero());
}

}  // namespace
