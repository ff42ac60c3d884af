#pragma once
// Small scenarios built in code for the DEM tests.
#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <cmath>
#include <numbers>
#include <utility>

#include "pb/dem/scenario.hpp"
#include "pb/dem/simulation.hpp"

namespace pb::dem::test {

/// Glass-like soft material: ρ = 2500, G = 10 MPa, ν = 0.25.
inline Material soft(const std::string& name = "grain") { return Material{name, 2500.0, 1e7, 0.25}; }

/// One particle material "grain" and one wall material "wall", one pair law for all pairs.
inline Scenario base_scenario(const Interaction& in, double radius = 0.5e-3) {
  Scenario s;
  s.seed = 7;
  s.gravity = Eigen::Vector3d::Zero();
  s.rayleigh_fraction = 0.05;
  s.duration = 1.0;
  const int g = s.materials.add(soft("grain"));
  const int w = s.materials.add(Material{"wall", 2500.0, 1e7, 0.25});
  s.materials.set_interaction(g, g, in);
  s.materials.set_interaction(g, w, in);
  s.shapes.push_back(sphere_shape("ball", radius));
  return s;
}

inline Wall plane_wall(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, int material = 1) {
  Wall w;
  w.kind = Wall::Kind::plane;
  w.point = point;
  w.normal = normal.normalized();
  w.material = material;
  return w;
}

/// A triangle-mesh wall.
inline Wall mesh_wall(pb::TriMesh mesh, int material = 1) {
  Wall w;
  w.kind = Wall::Kind::mesh;
  w.mesh = std::move(mesh);
  w.material = material;
  return w;
}

/// A closed axis-aligned box holding the particles inside.
inline Wall box_wall(const Eigen::Vector3d& min, const Eigen::Vector3d& max, int material = 1) {
  Wall w;
  w.kind = Wall::Kind::box;
  w.min = min;
  w.max = max;
  w.material = material;
  return w;
}

inline Particle ball(const Eigen::Vector3d& x, const Eigen::Vector3d& v = Eigen::Vector3d::Zero(), int shape = 0) {
  Particle p;
  p.shape = shape;
  p.material = 0;
  p.position = x;
  p.velocity = v;
  return p;
}

/// Two runs bit for bit: every body's position, velocity, orientation and angular
/// momentum, and the clock.
inline void expect_identical(const Simulation& a, const Simulation& b) {
  ASSERT_EQ(a.bodies().size(), b.bodies().size());
  for (std::size_t i = 0; i < a.bodies().size(); ++i) {
    ASSERT_EQ(a.bodies().x[i], b.bodies().x[i]) << "body " << i;
    ASSERT_EQ(a.bodies().v[i], b.bodies().v[i]) << "body " << i;
    ASSERT_EQ(a.bodies().q[i].coeffs(), b.bodies().q[i].coeffs()) << "body " << i;
    ASSERT_EQ(a.bodies().L[i], b.bodies().L[i]) << "body " << i;
  }
  EXPECT_EQ(a.time(), b.time());
}

}  // namespace pb::dem::test
