// Normal impacts against closed forms: restitution, Hertz contact time, energy conservation.
#include <gtest/gtest.h>

#include "dem_fixtures.hpp"
#include <cmath>

#include "pb/dem/contact_law.hpp"

namespace {
using namespace pb::dem;
using namespace pb::dem::test;

struct Impact {
  double cor;
  double contact_time;
};

/// How an impact is stepped: the time step as a fraction of the Rayleigh time, where in a
/// step the contact begins (the first gap over v dt), and the normal integration.
struct Stepping {
  double rayleigh_fraction = 0.02;  // ~130 steps per contact at 2 m/s
  double phase = HUGE_VAL;  // gap / (v dt); not finite: a gap of 0.001 r
  bool substep = true;
};

/// Sphere hitting a floor (or a second, free sphere) head-on at speed v, no gravity.
Impact normal_impact(double e, double v, bool sphere_sphere, const Stepping& how = {}) {
  Interaction in;
  in.restitution = e;
  in.friction = 0.5;
  const double r = 0.5e-3;
  Scenario s = base_scenario(in, r);
  s.rayleigh_fraction = how.rayleigh_fraction;
  s.substep_normal = how.substep;
  const double dt = resolve_time_step(s);
  const double gap = std::isfinite(how.phase) ? how.phase * v * dt : 0.001 * r;
  if (sphere_sphere) {
    s.particles.push_back(ball({0, 0, r + gap / 2}, {0, 0, -v / 2}));
    s.particles.push_back(ball({0, 0, -r - gap / 2}, {0, 0, v / 2}));
  } else {
    s.walls.push_back(plane_wall({0, 0, 0}, {0, 0, 1}));
    s.particles.push_back(ball({0, 0, r + gap}, {0, 0, -v}));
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

// At the time steps people run (10-20 % of the Rayleigh time, about 13 steps per contact at
// 2 m/s) and wherever in a step the contact begins, the sub-stepped normal motion keeps the
// input restitution within 1 %; one force evaluation per step (velocity Verlet, as
// LIGGGHTS) is several per cent off for strong damping.
TEST(NormalImpact, RestitutionWithinOnePercentAtProductionTimeSteps) {
  double worst_verlet = 0.0;
  for (bool pair : {false, true})
    for (double fraction : {0.1, 0.2})
      for (double e : {0.1, 0.3, 0.6, 0.9})
        for (double v : {0.1, 0.5, 2.0})
          for (double phase : {0.125, 0.375, 0.625, 0.875}) {
            const Impact im = normal_impact(e, v, pair, {fraction, phase, true});
            EXPECT_NEAR(im.cor / e, 1.0, 0.01) << (pair ? "sphere-sphere" : "sphere-wall") << " dt/T_R=" << fraction
                                               << " e=" << e << " v=" << v << " phase=" << phase;
            if (fraction == 0.2 && e == 0.1)
              worst_verlet = std::max(worst_verlet, std::abs(normal_impact(e, v, pair, {fraction, phase, false}).cor / e - 1));
          }
  EXPECT_GT(worst_verlet, 0.03);
}

// Four spheres dropped in a column onto a floor at 20 % T_R come to rest at the Hertz
// overlaps of the weights they carry (each contact sub-stepped through its impact, then per
// step; a contact's own force is taken out of the accelerations its sub-steps see).
TEST(NormalImpact, DroppedColumnRestsAtHertzOverlaps) {
  Interaction in;
  in.restitution = 0.3;
  in.friction = 0.5;
  const double r = 0.5e-3, g = 9.81;
  Scenario s = base_scenario(in, r);
  s.rayleigh_fraction = 0.2;
  s.gravity = {0, 0, -g};
  s.walls.push_back(plane_wall({0, 0, 0}, {0, 0, 1}));
  const int n = 4;
  for (int k = 0; k < n; ++k) s.particles.push_back(ball({0, 0, r + k * 2.05 * r + 0.1 * r}));
  const double E_star = s.materials.law(0, 0).E_star, E_wall = s.materials.law(0, 1).E_star;
  Simulation sim(std::move(s));
  sim.run_until(0.3);
  const auto& b = sim.bodies();
  const double weight = b.mass[0] * g;
  auto hertz_overlap = [](double F, double Es, double R) { return std::pow(F / (4.0 / 3.0 * Es * std::sqrt(R)), 2.0 / 3.0); };
  EXPECT_NEAR((r - b.x[0].z()) / hertz_overlap(n * weight, E_wall, r), 1.0, 1e-3);
  for (int k = 1; k < n; ++k) {
    const double overlap = 2 * r - (b.x[k].z() - b.x[k - 1].z());
    EXPECT_NEAR(overlap / hertz_overlap((n - k) * weight, E_star, r / 2), 1.0, 1e-3) << "contact " << k;
    EXPECT_LT(b.v[k].norm(), 1e-6);
  }
  EXPECT_EQ(sim.contact_count(), static_cast<std::size_t>(n));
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
