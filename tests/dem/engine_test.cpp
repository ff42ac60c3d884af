// Engine invariants: determinism, checkpoint/resume bit for bit, factories, domain removal.
#include <gtest/gtest.h>

#include "dem_fixtures.hpp"
#include "pb/core/error.hpp"
#include "support/temp_dir.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace {
using namespace pb::dem;
using namespace pb::dem::test;

Scenario pour() {
  Interaction in;
  in.restitution = 0.3;
  in.friction = 0.5;
  in.rolling_friction = 0.05;
  Scenario s = base_scenario(in, 0.5e-3);
  s.gravity = {0, 0, -9.81};
  s.rayleigh_fraction = 0.2;
  s.shapes.push_back(clump_shape("pair", {{Eigen::Vector3d(-0.25e-3, 0, 0), 0.4e-3}, {Eigen::Vector3d(0.25e-3, 0, 0), 0.4e-3}}));
  s.walls.push_back(box_wall({-4e-3, -4e-3, 0}, {4e-3, 4e-3, 40e-3}));
  for (int shape : {0, 1}) {
    Factory f;
    f.shape = shape;
    f.count = 60;
    f.region_min = {-3.5e-3, -3.5e-3, 5e-3};
    f.region_max = {3.5e-3, 3.5e-3, 20e-3};
    f.velocity = {0, 0, -0.2};
    s.factories.push_back(f);
  }
  return s;
}

TEST(Engine, SameSeedSameResult) {
  Simulation a(pour()), b(pour());
  for (int i = 0; i < 3000; ++i) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.stats().inserted, 120);
  expect_identical(a, b);
}

TEST(Engine, ResumeFromCheckpointEqualsTheUninterruptedRun) {
  pb::test::TempDir dir;
  Simulation whole(pour());
  for (int i = 0; i < 4000; ++i) whole.step();
  Simulation first(pour());
  for (int i = 0; i < 2000; ++i) first.step();
  first.save_checkpoint(dir / "ck.bin");
  Simulation second(pour());
  second.load_checkpoint(dir / "ck.bin");
  for (int i = 0; i < 2000; ++i) second.step();
  expect_identical(whole, second);
  EXPECT_EQ(whole.stats().steps, second.stats().steps);
}

TEST(Engine, CorruptCheckpointIsAClearError) {
  pb::test::TempDir dir;
  pb::test::write_text(dir / "bad.bin", "not a checkpoint");
  Simulation s(pour());
  EXPECT_THROW(s.load_checkpoint(dir / "bad.bin"), pb::Error);
}

// A factory places bodies at random; the engine then orders them by the cells of their
// centres (z, y, x), keeping every body with its id, elements and contact memory.
TEST(Engine, InsertedBodiesAreSortedInSpace) {
  Scenario s = pour();
  s.factories.resize(1);
  s.factories[0].count = 1500;
  s.factories[0].region_min = {-7.5e-3, -7.5e-3, 5e-3};
  s.factories[0].region_max = {7.5e-3, 7.5e-3, 55e-3};
  s.walls[0] = box_wall({-8e-3, -8e-3, 0}, {8e-3, 8e-3, 60e-3});
  Simulation sim(std::move(s));
  sim.step();
  const auto& b = sim.bodies();
  ASSERT_EQ(b.size(), 1500u);
  std::vector<long> ids(b.id.begin(), b.id.end());
  std::sort(ids.begin(), ids.end());
  for (long k = 0; k < 1500; ++k) ASSERT_EQ(ids[k], k);
  const double h = 2 * largest_element_radius(sim.scenario());
  double zmin = 1e9;
  for (const auto& x : b.x) zmin = std::min(zmin, x.z());
  for (std::size_t i = 1; i < b.size(); ++i)
    EXPECT_LE(std::floor((b.x[i - 1].z() - zmin) / h), std::floor((b.x[i].z() - zmin) / h)) << i;
  // Each body's element sits where its shape puts it.
  for (std::size_t k = 0; k < sim.elements().size(); ++k) {
    const int i = sim.elements().body[k];
    EXPECT_LE((sim.elements().x[k] - b.x[i]).norm(), 0.25e-3 + 1e-12);
  }
  // And the sorted state runs on: it settles in the box without a blow-up.
  sim.run_until(0.05);
  EXPECT_EQ(sim.bodies().size(), 1500u);
}

TEST(Engine, MassRateFactoryInsertsAtTheRequestedRate) {
  Scenario s = pour();
  s.factories.resize(1);
  s.factories[0].count = 0;
  const double body_mass = 2500 * s.shapes[0].volume;
  s.factories[0].mass_rate = 100 * body_mass;  // 100 spheres per second
  s.factories[0].total_mass = 30 * body_mass;
  Simulation sim(std::move(s));
  sim.run_until(0.2);
  EXPECT_NEAR(static_cast<double>(sim.stats().inserted), 20.0, 1.0);
  sim.run_until(0.5);
  EXPECT_EQ(sim.stats().inserted, 30);
}

// The throughput of a pour is the spheres advanced per step summed over its steps, not the
// final count times the steps (which overstates a growing bed's rate by its growth).
TEST(Engine, TheWorkCountFollowsAGrowingBed) {
  Scenario s = pour();
  s.factories.resize(1);
  s.factories[0].count = 0;
  const double body_mass = 2500 * s.shapes[0].volume;
  s.factories[0].mass_rate = 100 * body_mass;
  s.factories[0].total_mass = 30 * body_mass;
  Simulation sim(std::move(s));
  double spheres_stepped = 0.0;
  while (sim.time() < 0.2) {
    sim.step();
    spheres_stepped += static_cast<double>(sim.elements().size());
  }
  EXPECT_DOUBLE_EQ(sim.stats().element_steps, spheres_stepped);
  EXPECT_LT(sim.stats().element_steps, 0.75 * sim.stats().steps * static_cast<double>(sim.elements().size()));
  EXPECT_GT(sim.stats().element_steps, 0.25 * sim.stats().steps * static_cast<double>(sim.elements().size()));
  EXPECT_DOUBLE_EQ(sim.stats().sphere_steps_per_s(), sim.stats().element_steps / sim.stats().wall_seconds);
}

TEST(Engine, BodiesLeavingTheDomainAreCounted) {
  Interaction in;
  Scenario s = base_scenario(in);
  s.gravity = {0, 0, -9.81};
  s.domain = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, -0.01), Eigen::Vector3d(1, 1, 1));
  s.particles.push_back(ball({0, 0, 0}));
  s.particles.push_back(ball({0.1, 0, 0}));
  s.particles.push_back(ball({0.1 + 1.01e-3, 0, 0}));  // a listed pair, through several rebuilds
  Simulation sim(std::move(s));
  EXPECT_EQ(sim.neighbour_pairs(), 1u);
  sim.run_until(0.1);
  EXPECT_EQ(sim.stats().lost, 3);
  EXPECT_EQ(sim.bodies().size(), 0u);
  EXPECT_GT(sim.stats().neighbour_builds, 3);
  EXPECT_EQ(sim.neighbour_pairs(), 0u);  // an empty system lists no pairs
  EXPECT_EQ(sim.contact_count(), 0u);
}

TEST(Engine, RemovalKeepsTheOthersAndTheirContacts) {
  Interaction in;
  in.restitution = 0.3;
  in.friction = 0.5;
  const double r = 0.5e-3;
  Scenario s = base_scenario(in, r);
  s.gravity = {0, 0, -9.81};
  s.domain = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, -0.005), Eigen::Vector3d(1, 1, 1));
  pb::TriMesh ledge;  // a floor under x > 0 only: bodies at x < 0 fall out of the domain
  ledge.vertices = {{0, -0.01, 0}, {0.01, -0.01, 0}, {0.01, 0.01, 0}, {0, 0.01, 0}};
  ledge.faces = {{0, 1, 2}, {0, 2, 3}};
  s.walls.push_back(mesh_wall(ledge));
  s.particles.push_back(ball({-0.003, 0, 2 * r}));      // falls
  s.particles.push_back(ball({0.003, 0, r}));           // rests on the ledge
  s.particles.push_back(ball({0.003, 0, 3 * r}));       // rests on the one below
  s.particles.push_back(ball({-0.006, 0, 4 * r}));      // falls
  Simulation sim(std::move(s));
  sim.run_until(0.2);
  EXPECT_EQ(sim.stats().lost, 2);
  ASSERT_EQ(sim.bodies().size(), 2u);
  EXPECT_EQ(sim.bodies().id[0], 1);
  EXPECT_EQ(sim.bodies().id[1], 2);
  EXPECT_NEAR(sim.bodies().x[0].z(), r, 0.01 * r);
  EXPECT_NEAR(sim.bodies().x[1].z(), 3 * r, 0.02 * r);
  EXPECT_LT(sim.kinetic_energy(), 1e-12);
  EXPECT_EQ(sim.contact_count(), 2u);
}

TEST(Engine, WallMotionAndParticlesAddedMidRun) {
  Interaction in;
  Scenario s = base_scenario(in);
  s.gravity = {0, 0, -9.81};
  Wall w = plane_wall({0, 0, 0}, {0, 0, 1});
  w.motion.kind = Motion::Kind::vibrate;
  w.motion.amplitude = 2e-3;
  w.motion.frequency = 8;
  w.motion.axis = {0, 0, 1};
  w.motion.start = 0.01;
  s.walls.push_back(w);
  Simulation sim(std::move(s));
  sim.run_until(0.04);
  const double t = sim.time();
  EXPECT_NEAR(sim.wall_displacement(0).z(), 2e-3 * std::sin(2 * std::numbers::pi * 8 * (t - 0.01)), 1e-12);
  EXPECT_EQ(sim.wall_displacement(0).head<2>().norm(), 0.0);
  const int i = sim.add_particle(ball({0, 0, 0.05}));
  EXPECT_EQ(sim.bodies().size(), 1u);
  sim.run_until(t + 0.02);
  EXPECT_NEAR(sim.bodies().v[i].z(), -9.81 * 0.02, 1e-3);  // free fall after insertion
}

TEST(Engine, EnergySurgeIsABlowUp) {
  Interaction in;
  in.restitution = 0.9;
  Scenario s = base_scenario(in);
  s.max_overlap = 1e9;   // only the energy check can see it
  s.time_step = 5e-5;    // ~1/10 of this contact's duration would be needed
  s.particles.push_back(ball({0, 0, 0}, {1, 2, -3}));
  // a small closed box: every bounce with this step adds energy
  s.walls.push_back(box_wall(Eigen::Vector3d::Constant(-1.5e-3), Eigen::Vector3d::Constant(1.5e-3)));
  Simulation sim(std::move(s));
  try {
    sim.run_until(0.5);
    FAIL() << "expected a blow-up error";
  } catch (const pb::Error& e) {
    EXPECT_NE(std::string(e.what()).find("kinetic energy jumped"), std::string::npos) << e.what();
  }
}

TEST(Engine, BlowUpIsReportedWithItsLikelyCause) {
  Interaction in;
  Scenario s = base_scenario(in);
  s.rayleigh_fraction = 1.0;
  s.time_step = 2e-4;  // far too large for this stiffness
  s.particles.push_back(ball({0, 0, 0}, {0, 0, -5}));
  s.walls.push_back(plane_wall({0, 0, -0.6e-3}, {0, 0, 1}));
  Simulation sim(std::move(s));
  try {
    sim.run_until(0.01);
    FAIL() << "expected a blow-up error";
  } catch (const pb::Error& e) {
    EXPECT_NE(std::string(e.what()).find("time step"), std::string::npos) << e.what();
  }
}

// A plane that moves a long way between neighbour-list builds: its contacts are found from
// the elements near it at the last build, so its own displacement must trigger a rebuild.
TEST(Engine, MovingPlaneIsNotMissedBetweenBuilds) {
  Interaction in;
  in.restitution = 0.5;
  in.friction = 0.3;
  Scenario s = base_scenario(in, 0.5e-3);
  Wall pusher = plane_wall({-3e-3, 0, 0}, {1, 0, 0});  // 2.5 mm from the sphere's surface, beyond the skin
  pusher.motion.kind = Motion::Kind::translate;
  pusher.motion.velocity = {0.5, 0, 0};
  s.walls.push_back(pusher);
  s.particles.push_back(ball({0, 0, 0}));
  Simulation sim(s);
  sim.run_until(0.02);  // the plane has moved 10 mm: far past the sphere's start
  const double plane_x = -3e-3 + 0.5 * sim.time();
  EXPECT_GT(sim.bodies().x[0].x(), plane_x + 0.4e-3);  // in front of the plane, not passed through
  EXPECT_GT(sim.bodies().v[0].x(), 0.5);              // and pushed (faster than the plane: elastic push-off)
}

/// A 10 x 10 x 9 simple-cubic block compressed by 0.05 % in a 12 x 12 x 40 mm box: every
/// neighbour in contact from the first step (~2,600 pairs plus the floor and side walls),
/// more than one thread's minimum. `dimers`: every third body a 2-sphere clump instead.
/// No rolling friction: its constant torque along ω̂ turns the round-off of a nearly still
/// sphere's spin into an O(1) change of direction, which a symmetric compressed block then
/// amplifies by ~10³ per 10 steps (a property of the model, seen as 1e-10 m after 80 steps);
/// without it runs on different thread counts agree to round-off over 300 steps.
Scenario compressed_block(bool dimers) {
  Interaction in;
  in.restitution = 0.3;
  in.friction = 0.5;
  Scenario s = base_scenario(in, 0.5e-3);
  s.gravity = {0, 0, -9.81};
  s.rayleigh_fraction = 0.2;
  if (dimers)  // (only then: its smaller spheres set a shorter time step)
    s.shapes.push_back(clump_shape("dimer", {{Eigen::Vector3d(-0.2e-3, 0, 0), 0.3e-3}, {Eigen::Vector3d(0.2e-3, 0, 0), 0.3e-3}}));
  s.walls.push_back(box_wall({0, 0, 0}, {12e-3, 12e-3, 40e-3}));
  const double pitch = 0.9995e-3;
  for (int k = 0; k < 900; ++k)
    s.particles.push_back(ball({(1.0 + (k % 10)) * pitch, (1.0 + (k / 10) % 10) * pitch, (0.4995 + k / 100) * pitch},
                               Eigen::Vector3d::Zero(), dimers && k % 3 == 1 ? 1 : 0));
  return s;
}

/// Body positions, angular momenta and the contact count after 300 steps on n threads.
struct BlockRun {
  std::vector<Eigen::Vector3d> x, L;
  std::size_t contacts;
};
BlockRun run_block(const Scenario& s, int n) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(n);
  Simulation sim(s);
  for (int k = 0; k < 300; ++k) sim.step();
  omp_set_num_threads(threads);
  return {sim.bodies().x, sim.bodies().L, sim.contact_count()};
}

double largest_distance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  return worst;
}

// The contact loop splits its elements between threads and reduces per-thread forces in a
// fixed order: two threads give the one-thread bed up to round-off.
TEST(Engine, TwoThreadsAgreeWithOne) {
  const Scenario s = compressed_block(/*dimers=*/false);
  const BlockRun one = run_block(s, 1), two = run_block(s, 2);
  ASSERT_EQ(one.x.size(), two.x.size());
  ASSERT_GT(one.contacts, 500u);  // still a bed in contact after the block relaxes, not a dilute gas
  EXPECT_LT(largest_distance(one.x, two.x), 1e-12) << "m, against a radius of 5e-4 m";
}

// The force sum waits for the earlier thread's contacts only where that thread writes
// (no barrier), the drift has shares of its own, and a clump may straddle two shares: a
// mixed bed of spheres and dimers run twice on two threads must give the same bits, and
// one thread the same bed up to round-off (an unsynchronised read of a half-summed force
// would differ by a whole contact force).
TEST(Engine, TwoThreadMixedBedIsDeterministic) {
  const Scenario s = compressed_block(/*dimers=*/true);
  const BlockRun two_a = run_block(s, 2), two_b = run_block(s, 2), one = run_block(s, 1);
  ASSERT_EQ(two_a.x.size(), 900u);
  for (std::size_t i = 0; i < two_a.x.size(); ++i) {
    ASSERT_EQ(two_a.x[i], two_b.x[i]) << "body " << i;
    ASSERT_EQ(two_a.L[i], two_b.L[i]) << "body " << i;
  }
  EXPECT_LT(largest_distance(one.x, two_a.x), 1e-12) << "m, against a radius of 5e-4 m";
}

}  // namespace
