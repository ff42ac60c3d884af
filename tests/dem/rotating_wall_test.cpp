// Rotating walls: the spin table, the wall velocity v + ω × r in the contact law (a sphere
// in a turning drum rolls without slip; a ball on a turntable mesh orbits at 2Ω/7).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_fixtures.hpp"
#include "pb/core/error.hpp"

namespace {
using namespace pb::dem;
using namespace pb::dem::test;

TEST(Spin, RateAndAngleFollowThePiecewiseLinearTable) {
  Spin sp;
  sp.axis = Eigen::Vector3d::UnitY();
  sp.rate = {{{0.0, 0.0}}, {{1.0, 2.0}}};  // a ramp to 2 rad/s in 1 s, then held
  EXPECT_DOUBLE_EQ(sp.rate_at(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(sp.rate_at(0.5), 1.0);
  EXPECT_DOUBLE_EQ(sp.rate_at(3.0), 2.0);
  EXPECT_DOUBLE_EQ(sp.angle_at(0.5), 0.25);  // ∫ 2t dt
  EXPECT_DOUBLE_EQ(sp.angle_at(1.0), 1.0);
  EXPECT_DOUBLE_EQ(sp.angle_at(2.0), 3.0);
  Spin constant;
  constant.rate = {{{0.5, 3.0}}};  // 3 rad/s from t = 0.5 s
  EXPECT_DOUBLE_EQ(constant.angle_at(0.4), 0.0);
  EXPECT_DOUBLE_EQ(constant.angle_at(1.5), 3.0);
}

TEST(Spin, PoseAndSurfaceVelocityTurnAboutThePivot) {
  Motion mo;
  mo.kind = Motion::Kind::translate;
  mo.velocity = {0, 0, 1};
  mo.spin.axis = Eigen::Vector3d::UnitZ();
  mo.spin.pivot = {1, 0, 0};
  mo.spin.rate = {{{0.0, std::numbers::pi / 2}}};  // a quarter turn per second
  const Eigen::Isometry3d T = mo.pose(1.0);
  EXPECT_LT((T * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(1, 0, 1)).norm(), 1e-12);  // the pivot only translates
  EXPECT_LT((T * Eigen::Vector3d(2, 0, 0) - Eigen::Vector3d(1, 1, 1)).norm(), 1e-12);
  const Eigen::Vector3d v = mo.surface_velocity(1.0, {1, 1, 1});  // the point now at pivot + u + ŷ
  EXPECT_LT((v - Eigen::Vector3d(-std::numbers::pi / 2, 0, 1)).norm(), 1e-12);
}

TEST(Spin, WallsThatCannotTurnAnalyticallyAreRefused) {
  Scenario s = base_scenario(Interaction{});
  Wall plane = plane_wall({0, 0, 0}, {0, 0, 1});
  plane.motion.spin.axis = Eigen::Vector3d::UnitX();
  plane.motion.spin.rate = {{{0.0, 1.0}}};
  s.walls.push_back(plane);
  EXPECT_THROW(s.check(), pb::Error);
  s.walls.back().motion.spin.axis = Eigen::Vector3d::UnitZ();  // about its normal: the same plane
  EXPECT_NO_THROW(s.check());
  Wall drum;
  drum.kind = Wall::Kind::cylinder;
  drum.normal = Eigen::Vector3d::UnitY();
  drum.radius = 0.01;
  drum.material = 1;
  drum.motion.spin.axis = Eigen::Vector3d::UnitY();
  drum.motion.spin.pivot = {0.001, 0, 0};  // off its axis
  drum.motion.spin.rate = {{{0.0, 1.0}}};
  s.walls.push_back(drum);
  EXPECT_THROW(s.check(), pb::Error);
}

Interaction grip() {
  Interaction in;
  in.restitution = 0.5;
  in.friction = 0.8;
  return in;
}

/// A sphere at the bottom of a drum turning about ŷ: it is spun up by the wall and rolls on
/// it without slip, so its surface at the contact moves with the drum's (Ω × r), ~ΩR.
TEST(RotatingWall, SphereInATurningDrumRollsWithoutSlip) {
  const double r = 1e-3, R = 10e-3, Omega = 2.0;
  Scenario s = base_scenario(grip(), r);
  s.gravity = {0, 0, -9.81};
  s.rayleigh_fraction = 0.15;
  Wall drum;
  drum.kind = Wall::Kind::cylinder;
  drum.normal = Eigen::Vector3d::UnitY();
  drum.radius = R;
  drum.material = 1;
  drum.motion.spin.axis = Eigen::Vector3d::UnitY();
  drum.motion.spin.rate = {{{0.0, Omega}}};
  s.walls.push_back(drum);
  s.particles.push_back(ball({0, 0, -(R - r) + 1e-6}));
  Simulation sim(std::move(s));
  sim.run_until(0.4);
  const Eigen::Vector3d x = sim.bodies().x[0], v = sim.bodies().v[0], w = sim.bodies().omega[0];
  const Eigen::Vector3d out = Eigen::Vector3d(x.x(), 0, x.z()).normalized();  // from the axis
  const Eigen::Vector3d xc = x + r * out;
  const Eigen::Vector3d sphere_at_contact = v + w.cross(r * out);
  const Eigen::Vector3d drum_at_contact = Omega * Eigen::Vector3d::UnitY().cross(Eigen::Vector3d(xc.x(), 0, xc.z()));
  EXPECT_NEAR(drum_at_contact.norm(), Omega * R, 0.01 * Omega * R);
  EXPECT_LT((sphere_at_contact - drum_at_contact).norm(), 0.02 * Omega * R) << "slipping on the drum";
  EXPECT_GT(w.norm() * r, 0.5 * Omega * R);  // it spins: the drum moves under it
  EXPECT_LT(std::abs(std::atan2(x.x(), -x.z())), 0.2);  // and it stays near the bottom
}

/// A flat mesh turning about its normal: a ball rolling on it without slip has its centre
/// velocity turn at 2Ω/7 (m dv/dt = F, I dω/dt = −a ẑ × F, no slip: dv/dt = (2/7) Ω ẑ × v),
/// a circle in the lab frame. The mesh is a grid of triangles, so the contact crosses edges.
TEST(RotatingWall, BallOnATurntableMeshCirclesAtTwoSeventhsOfItsRate) {
  const double a = 1e-3, Omega = 10.0, x0 = 0.010, v0 = 0.010, half = 0.025;
  Scenario s = base_scenario(grip(), a);
  s.gravity = {0, 0, -9.81};
  s.rayleigh_fraction = 0.15;
  pb::TriMesh plate;
  const int n = 10;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double h = 2 * half / n;
      append_mesh(plate, pb::rectangle_mesh({-half + i * h, -half + j * h, 0}, {h, 0, 0}, {0, h, 0}));
    }
  Wall table = mesh_wall(plate);
  table.motion.spin.axis = Eigen::Vector3d::UnitZ();
  table.motion.spin.rate = {{{0.0, Omega}}};
  s.walls.push_back(table);
  Particle p = ball({x0, 0, a - 1e-7}, {0, v0, 0});
  p.angular_velocity = {(Omega * x0 - v0) / a, 0, 0};  // no slip at the start: v + ω × (−a ẑ) = Ω ẑ × x
  s.particles.push_back(p);
  Simulation sim(std::move(s));
  const double T = 1.0;
  sim.run_until(T);
  const Eigen::Vector3d v = sim.bodies().v[0];
  const double turned = std::atan2(v.y(), v.x()) - std::atan2(v0, 0.0);
  const double expect = std::remainder(2.0 / 7.0 * Omega * T, 2 * std::numbers::pi);
  EXPECT_NEAR(std::remainder(turned - expect, 2 * std::numbers::pi), 0.0, 0.02 * 2.0 / 7.0 * Omega * T);
  EXPECT_NEAR(v.head<2>().norm(), v0, 0.02 * v0);
  EXPECT_NEAR(sim.bodies().x[0].z(), a, 0.01 * a);  // still on the plate
}

/// A paddle (a vertical rectangle from the axis out along +x) turning about ẑ at Ω meets a
/// sphere resting on the +y axis when it has turned through π/2 less the sphere's angular
/// half-width, and then pushes it along −x at about the paddle's speed there.
TEST(RotatingWall, TurningPaddleMeetsTheSphereWhenItHasTurnedToIt) {
  const double a = 1e-3, d = 0.010, Omega = 1.0;
  Scenario s = base_scenario(grip(), a);
  Wall paddle = mesh_wall(pb::rectangle_mesh({0, 0, -0.005}, {0.02, 0, 0}, {0, 0, 0.01}));
  paddle.motion.spin.axis = Eigen::Vector3d::UnitZ();
  paddle.motion.spin.rate = {{{0.0, Omega}}};
  s.walls.push_back(paddle);
  s.particles.push_back(ball({0, d, 0}));
  Simulation sim(std::move(s));
  const double meet = (std::numbers::pi / 2 - std::asin(a / d)) / Omega;
  sim.run_until(meet - 0.02);
  EXPECT_EQ(sim.bodies().v[0].norm(), 0.0) << "touched before the paddle got there";
  sim.run_until(meet + 0.1);
  const Eigen::Vector3d v = sim.bodies().v[0];
  EXPECT_LT(v.x(), -0.5 * Omega * d);  // pushed ahead of the paddle, now near the +y axis
  EXPECT_LT(std::abs(v.z()), 1e-9);
}

}  // namespace
