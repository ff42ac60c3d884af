// Scenario-level checks with analytic answers: incline rolling/sliding, JKR hanging sphere,
// rigid clumps, mesh walls.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <utility>

#include "dem_fixtures.hpp"
#include "pb/core/mass_properties.hpp"

namespace {
using namespace pb::dem;
using namespace pb::dem::test;
constexpr double kG = 9.81;

/// A plane through the origin with normal n, as a grid of squares of side `cell` (two
/// triangles each, every other square split along its other diagonal), covering
/// [−2, 4] × [−1, 1] mm of its own coordinates (down-slope u, across v).
pb::TriMesh triangulated_plane(const Eigen::Vector3d& n, const Eigen::Vector3d& down, double cell) {
  const Eigen::Vector3d across = n.cross(down).normalized();
  pb::TriMesh m;
  const int nu = static_cast<int>(std::lround(6e-3 / cell)), nv = static_cast<int>(std::lround(2e-3 / cell));
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) m.vertices.push_back(down * (-2e-3 + i * cell) + across * (-1e-3 + j * cell));
  auto at = [&](int i, int j) { return j * (nu + 1) + i; };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      // Faces wound so that their normal is +n.
      const bool other = (i + j) % 2 != 0;
      std::array<int, 3> f1 = other ? std::array<int, 3>{a, b, d} : std::array<int, 3>{a, b, c};
      std::array<int, 3> f2 = other ? std::array<int, 3>{b, c, d} : std::array<int, 3>{a, c, d};
      for (auto* f : {&f1, &f2}) {
        const Eigen::Vector3d fn = (m.vertices[(*f)[1]] - m.vertices[(*f)[0]]).cross(m.vertices[(*f)[2]] - m.vertices[(*f)[0]]);
        if (fn.dot(n) < 0) std::swap((*f)[1], (*f)[2]);
        m.faces.push_back(*f);
      }
    }
  return m;
}

/// Acceleration along an incline of angle θ (floor through the origin, gravity −z): an
/// analytic plane, or (cell > 0) the same plane as a mesh of triangles of that size.
double incline_acceleration(double theta, double mu, double mu_r, double cell = 0.0) {
  Interaction in;
  in.restitution = 0.2;
  in.friction = mu;
  in.rolling_friction = mu_r;
  const double r = 0.5e-3;
  Scenario s = base_scenario(in, r);
  s.gravity = {0, 0, -kG};
  const Eigen::Vector3d n(-std::sin(theta), 0, std::cos(theta));  // slope falls towards +x
  const Eigen::Vector3d down(-std::cos(theta), 0, -std::sin(theta));  // unit vector down-slope
  s.walls.push_back(cell > 0 ? mesh_wall(triangulated_plane(n, down, cell)) : plane_wall({0, 0, 0}, n));
  // Resting on the slope, at its static overlap.
  const double mass = 2500 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const PairLaw law = s.materials.law(0, 1);
  const double delta = std::pow(mass * kG * std::cos(theta) / (4.0 / 3.0 * law.E_star * std::sqrt(r)), 2.0 / 3.0);
  s.particles.push_back(ball(n * (r - delta)));
  Simulation sim(std::move(s));
  sim.run_until(0.01);
  const double v1 = sim.bodies().v[0].dot(down), t1 = sim.time();
  sim.run_until(0.03);
  const double v2 = sim.bodies().v[0].dot(down), t2 = sim.time();
  return (v2 - v1) / (t2 - t1);
}

TEST(Incline, RollsWithoutSlipBelowTheCriticalAngle) {
  const double mu = 0.5, mu_r = 0.05, theta = 0.4;  // tan θ = 0.42 < 7μ/2
  const double a = incline_acceleration(theta, mu, mu_r);
  EXPECT_NEAR(a / (5.0 / 7.0 * kG * (std::sin(theta) - mu_r * std::cos(theta))), 1.0, 0.01);
  EXPECT_NEAR(incline_acceleration(theta, mu, 0.0) / (5.0 / 7.0 * kG * std::sin(theta)), 1.0, 0.01);
}

// On a plane of 0.1 mm triangles (a tenth of the sphere's diameter) the contact crosses
// ~40 edges in the timed 20 ms. With its tangential spring carried from triangle to
// triangle the sphere rolls and slides as on the analytic plane, to round-off (10⁻¹³ here);
// restarting the spring at each edge, as before, put the rolling sphere 6 × 10⁻⁶ off
// (10⁻⁹ with rolling friction): the slip while the spring builds up again.
TEST(Incline, ATriangulatedInclineIsThePlane) {
  const double theta = 0.4;
  for (const auto& [mu, mu_r] : {std::pair{0.5, 0.05}, std::pair{0.5, 0.0}, std::pair{0.1, 0.0}}) {
    const double plane = incline_acceleration(theta, mu, mu_r);
    EXPECT_NEAR(incline_acceleration(theta, mu, mu_r, 0.1e-3) / plane, 1.0, 1e-10) << "mu " << mu << ", mu_r " << mu_r;
  }
}

TEST(Incline, SlidesAboveTheCriticalAngle) {
  const double mu = 0.1, theta = 0.5;  // tan θ = 0.55 > 7μ/2 = 0.35
  const double a = incline_acceleration(theta, mu, 0.0);
  EXPECT_NEAR(a / (kG * (std::sin(theta) - mu * std::cos(theta))), 1.0, 0.01);
}

/// Sphere stuck under a ceiling by JKR with weight = factor × 3πγR*; returns its drop.
double hanging_drop(double factor, double overlap = 1e-4) {
  Interaction in;
  in.restitution = 0.3;
  in.friction = 0.5;
  in.surface_energy = 0.05;
  const double r = 0.5e-3;
  Scenario s = base_scenario(in, r);
  const double mass = 2500 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  s.gravity = {0, 0, -factor * 3 * std::numbers::pi * 0.05 * r / mass};
  s.walls.push_back(plane_wall({0, 0, 0}, {0, 0, -1}));  // ceiling, particles below
  s.particles.push_back(ball({0, 0, -r * (1 - overlap)}));  // touching: the JKR bond forms
  Simulation sim(std::move(s));
  sim.run_until(0.02);
  return -r - sim.bodies().x[0].z();
}

TEST(Jkr, SphereHangsBelowPullOffAndFallsAbove) {
  const double r = 0.5e-3;
  EXPECT_LT(hanging_drop(0.7), 0.05 * r);
  EXPECT_GT(hanging_drop(1.3), 2.0 * r);
  // The bond forms at exactly zero overlap (δ >= 0), not only once the sphere overlaps.
  EXPECT_LT(hanging_drop(0.7, 0.0), 0.05 * r);
}

TEST(Jkr, SpheresExactlyTouchingPullIntoContact) {
  Interaction in;
  in.restitution = 0.3;
  in.surface_energy = 0.05;
  const double r = 0.5e-3;
  Scenario s = base_scenario(in, r);
  s.particles.push_back(ball({r, 0, 0}));
  s.particles.push_back(ball({-r, 0, 0}));  // centres exactly 2r apart: zero overlap
  Simulation sim(std::move(s));
  sim.run_until(2e-3);
  // The JKR attraction at δ = 0 pulls them to the equilibrium overlap (the Hertz law would
  // leave them as they are).
  EXPECT_LT((sim.bodies().x[0] - sim.bodies().x[1]).norm(), 2 * r * (1 - 1e-4));
}

std::vector<pb::Sphere> asymmetric_clump() {
  return {{Eigen::Vector3d(0, 0, 0), 0.5e-3}, {Eigen::Vector3d(0.5e-3, 0.1e-3, 0), 0.35e-3},
          {Eigen::Vector3d(-0.2e-3, 0.45e-3, 0.1e-3), 0.3e-3}, {Eigen::Vector3d(0.1e-3, -0.2e-3, 0.4e-3), 0.25e-3}};
}

TEST(Clump, MassAndInertiaComeFromTheUnion) {
  const auto spheres = asymmetric_clump();
  const Shape s = clump_shape("c", spheres);
  const auto mp = pb::sphere_union_mass_properties(spheres, 96);
  EXPECT_NEAR(s.volume / mp.volume, 1.0, 5e-3);
  EXPECT_LT(s.volume, 0.95 * pb::sphere_volume_sum(spheres));  // not the naive sum
  const Eigen::Vector3d pm = pb::principal_moments(mp.inertia);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.inertia[k] / pm[k], 1.0, 5e-3);
  // Body frame: centroid at the origin.
  const auto body = pb::sphere_union_mass_properties(s.spheres, 96);
  EXPECT_LT(body.centroid.norm(), 1e-3 * 1e-3);
}

TEST(Clump, TorqueFreeRotationConservesMomentumAndEnergy) {
  Interaction in;
  Scenario s = base_scenario(in);
  s.shapes.push_back(clump_shape("c", asymmetric_clump()));
  Particle p = ball({0, 0, 0}, {0.01, 0, 0}, 1);
  p.angular_velocity = {30.0, -50.0, 80.0};  // not about a principal axis: tumbling
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()));
  s.particles.push_back(p);
  s.time_step = 2e-6;
  Simulation sim(std::move(s));
  const double k0 = sim.kinetic_energy();
  const Eigen::Vector3d L0 = sim.angular_momentum();
  const Eigen::Vector3d w0 = sim.bodies().omega[0];
  for (int i = 0; i < 10000; ++i) sim.step();
  EXPECT_NEAR(sim.kinetic_energy() / k0, 1.0, 5e-3);
  EXPECT_LT((sim.angular_momentum() - L0).norm() / L0.norm(), 5e-3);
  EXPECT_GT((sim.bodies().omega[0] - w0).norm(), 0.05 * w0.norm());  // it really tumbles
}

// A sphere's orientation changes nothing else: integrated (q̇ = ½(0, ω)q) only when asked
// for, and the motion is the same bit for bit either way.
TEST(Sphere, OrientationIsTrackedOnlyOnRequest) {
  Interaction in;
  std::vector<Eigen::Vector3d> x, w;
  for (bool track : {false, true}) {
    Scenario s = base_scenario(in);
    s.sphere_orientation = track;
    s.gravity = {0, 0, -kG};
    Particle p = ball({0, 0, 0}, {0.01, 0, 0});
    p.angular_velocity = {0.0, 0.0, 20.0};
    s.particles.push_back(p);
    s.time_step = 1e-5;
    Simulation sim(std::move(s));
    for (int i = 0; i < 5000; ++i) sim.step();  // 0.05 s: 1 rad about z
    const Eigen::AngleAxisd turned(sim.bodies().q[0]);
    if (track) {
      EXPECT_NEAR(turned.angle(), 1.0, 1e-6);
      EXPECT_NEAR(turned.axis().z(), 1.0, 1e-12);
    } else {
      EXPECT_EQ(sim.bodies().q[0].coeffs(), Eigen::Quaterniond::Identity().coeffs());
    }
    x.push_back(sim.bodies().x[0]), w.push_back(sim.bodies().omega[0]);
  }
  EXPECT_EQ(x[0], x[1]);
  EXPECT_EQ(w[0], w[1]);
  EXPECT_NEAR(x[0].z(), -0.5 * kG * 0.05 * 0.05, 1e-9);  // it did fall
}

TEST(Clump, RestsOnAStableFace) {
  // Three spheres in a row: stable lying down, unstable standing on an end.
  Interaction in;
  in.restitution = 0.2;
  in.friction = 0.5;
  Scenario s = base_scenario(in);
  s.gravity = {0, 0, -kG};
  const double r = 0.4e-3;
  s.shapes.push_back(clump_shape("rod", {{Eigen::Vector3d(-0.6e-3, 0, 0), r}, {Eigen::Vector3d(0, 0, 0), r},
                                         {Eigen::Vector3d(0.6e-3, 0, 0), r}}));
  s.walls.push_back(plane_wall({0, 0, 0}, {0, 0, 1}));
  Particle p = ball({0, 0, 2.0e-3}, Eigen::Vector3d::Zero(), 1);
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.2, Eigen::Vector3d(0, 1, 0)));  // nearly upright
  s.particles.push_back(p);
  Simulation sim(std::move(s));
  sim.run_until(0.4);
  const auto& b = sim.bodies();
  const Eigen::Vector3d axis = b.q[0].toRotationMatrix().col(0);  // the rod's long (principal) axis
  EXPECT_LT(std::abs(axis.z()), 0.02);            // lying flat
  EXPECT_NEAR(b.x[0].z(), r, 0.02 * r);           // centre one radius above the floor
  EXPECT_LT(sim.kinetic_energy(), 1e-12);
}

pb::TriMesh square_floor(double half) {
  pb::TriMesh m;
  m.vertices = {{-half, -half, 0}, {half, -half, 0}, {half, half, 0}, {-half, half, 0}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};  // shared edge along the diagonal
  return m;
}

TEST(MeshWall, NormalForceIsSmoothAcrossASharedEdge) {
  Interaction in;
  in.restitution = 0.2;
  in.friction = 0.0;
  const double r = 0.5e-3;
  Scenario s = base_scenario(in, r);
  s.gravity = {0, 0, -kG};
  s.walls.push_back(mesh_wall(square_floor(5e-3)));
  const double mass = 2500 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double delta = std::pow(mass * kG / (4.0 / 3.0 * s.materials.law(0, 1).E_star * std::sqrt(r)), 2.0 / 3.0);
  // Slides (frictionless) across the diagonal edge y = x.
  s.particles.push_back(ball({-2e-3, 1e-3, r - delta}, {0.1, -0.05, 0}));
  Simulation sim(std::move(s));
  sim.run_until(0.005);
  double fmin = 1e300, fmax = 0;
  bool crossed_before = false, crossed_after = false;
  while (sim.time() < 0.05) {
    sim.step();
    const auto& x = sim.bodies().x[0];
    const double fz = sim.total_force(0).z() + mass * kG;  // contact force only
    fmin = std::min(fmin, fz);
    fmax = std::max(fmax, fz);
    (x.y() > x.x() ? crossed_before : crossed_after) = true;
    ASSERT_EQ(sim.contact_count(), 1u);
  }
  EXPECT_TRUE(crossed_before && crossed_after);
  EXPECT_NEAR(fmin / (mass * kG), 1.0, 1e-3);
  EXPECT_NEAR(fmax / (mass * kG), 1.0, 1e-3);
}

pb::TriMesh cylinder_mesh(double R, double z0, double z1, int segments) {
  pb::TriMesh m;
  for (int k = 0; k < segments; ++k) {
    const double a = 2 * std::numbers::pi * k / segments;
    m.vertices.emplace_back(R * std::cos(a), R * std::sin(a), z0);
    m.vertices.emplace_back(R * std::cos(a), R * std::sin(a), z1);
  }
  for (int k = 0; k < segments; ++k) {
    const int a = 2 * k, b = 2 * ((k + 1) % segments);
    m.faces.push_back({a, b, a + 1});
    m.faces.push_back({b, b + 1, a + 1});
  }
  return m;
}

TEST(MeshWall, SphereInAMeshCylinderMatchesTheAnalyticCylinder) {
  Interaction in;
  in.restitution = 0.6;
  in.friction = 0.3;
  const double r = 0.5e-3, R = 3e-3;
  auto run = [&](bool mesh) {
    Scenario s = base_scenario(in, r);
    s.gravity = {0, 0, -kG};
    s.walls.push_back(plane_wall({0, 0, 0}, {0, 0, 1}));
    Wall w;
    w.material = 1;
    if (mesh) {
      w.kind = Wall::Kind::mesh;
      w.mesh = cylinder_mesh(R / std::cos(std::numbers::pi / 720), -1e-3, 10e-3, 720);  // inscribed radius R
    } else {
      w.kind = Wall::Kind::cylinder;
      w.normal = {0, 0, 1};
      w.radius = R;
    }
    s.walls.push_back(w);
    s.particles.push_back(ball({0, 0, 1e-3}, {0.3, 0.1, 0}));
    Simulation sim(std::move(s));
    sim.run_until(0.012);  // through the first wall impact (at ~8 ms), which reverses v_radial
    return std::pair{sim.bodies().x[0], sim.bodies().v[0]};
  };
  const auto [xa, va] = run(false);
  const auto [xm, vm] = run(true);
  EXPECT_LT(Eigen::Vector2d(va.x(), va.y()).dot(Eigen::Vector2d(0.3, 0.1)), 0.0);  // bounced back
  EXPECT_LT((va - vm).norm(), 0.01 * va.norm()) << va.transpose() << " vs " << vm.transpose();
  EXPECT_LT((xa - xm).norm(), 0.02 * r) << xa.transpose() << " vs " << xm.transpose();
}

}  // namespace
