// Normal impacts against closed forms: restitution, Hertz contact time, energy conservation.
#include <gtest/gtest.h>

#include "dem_fixtures.hpp"
#include "pb/dem/contact_law.hpp"

namespace {
using namespace pb::dem;
using namespace pb::dem::test;

struct Impact {
  double cor;
  double contact_time;
};

/// Sphere hitting a floor (or a second, free sphere) head-on at speed v, no gravity.
Impact normal_impact(double e, double v, bool sphere_sphere) {
  Interaction in;
  in.restitution = e;
  in.friction = 0.5;
  const double r = 0.5e-3;
  Scenario s = base_scenario(in, r);
  s.rayleigh_fraction = 0.02;  // ~130 steps per contact at 2 m/s (see docs/dem.md for coarser steps)
  if (sphere_sphere) {
    s.particles.push_back(ball({0, 0, r * 1.001}, {0, 0, -v / 2}));
    s.particles.push_back(ball({0, 0, -r * 1.001}, {0, 0, v / 2}));
  } else {
    s.walls.push_back(plane_wall({0, 0, 0}, {0, 0, 1}));
    s.particles.push_back(ball({0, 0, r * 1.001}, {0, 0, -v}));
  }
  Simulation sim(std::move(s));
  double t_in = -1, t_out = -1;
  while (sim.time() < 0.05) {
    sim.step();
    const bool touching = sim.contact_count() > 0;
    if (touching && t_in < 0) t_in = sim.time() - sim.dt();
    if (!touching && t_in >= 0) {
      t_out = sim.time() - sim.dt();
      break;
    }
  }
  const auto& b = sim.bodies();
  const double v_out = sphere_sphere ? (b.v[0].z() - b.v[1].z()) : b.v[0].z();
  return {v_out / v, t_out - t_in};
}

TEST(NormalImpact, RestitutionIsReproducedAtAnySpeed) {
  for (bool pair : {false, true})
    for (double e : {0.1, 0.3, 0.6, 0.9})
      for (double v : {0.1, 2.0}) {
        const Impact im = normal_impact(e, v, pair);
        EXPECT_NEAR(im.cor / e, 1.0, 0.01) << (pair ? "sphere-sphere" : "sphere-wall") << " e=" << e << " v=" << v;
      }
}

TEST(NormalImpact, ContactTimeMatchesHertz) {
  const double r = 0.5e-3;
  const Material m = soft();
  const double E_star = 1.0 / (2 * (1 - m.poisson * m.poisson) / m.youngs_modulus());
  const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  for (double v : {0.1, 2.0}) {
    const Impact wall = normal_impact(1.0, v, false);
    EXPECT_NEAR(wall.contact_time / hertz_contact_time(mass, r, E_star, v), 1.0, 0.03) << "wall v=" << v;
    const Impact pair = normal_impact(1.0, v, true);
    EXPECT_NEAR(pair.contact_time / hertz_contact_time(mass / 2, r / 2, E_star, v), 1.0, 0.03) << "pair v=" << v;
  }
}

TEST(NormalImpact, ElasticBouncesConserveEnergy) {
  Interaction in;
  in.restitution = 1.0;
  in.friction = 0.0;
  const double r = 0.5e-3;
  Scenario s = base_scenario(in, r);
  s.gravity = {0, 0, -9.81};
  s.walls.push_back(plane_wall({0, 0, 0}, {0, 0, 1}));
  s.particles.push_back(ball({0, 0, r + 0.2e-3}));
  Simulation sim(std::move(s));
  const double m = sim.bodies().mass[0];
  auto energy = [&] { return sim.kinetic_energy() + m * 9.81 * sim.bodies().x[0].z(); };
  const double e0 = energy();
  int bounces = 0;
  bool touching = false;
  while (bounces < 100) {
    sim.step();
    const bool now = sim.contact_count() > 0;
    if (touching && !now) ++bounces;
    touching = now;
    ASSERT_LT(sim.time(), 10.0);
  }
  for (int k = 0; k < 200; ++k) sim.step();  // well clear of the floor
  EXPECT_NEAR(energy() / e0, 1.0, 1e-3);
}

}  // namespace
