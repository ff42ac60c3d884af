// Checkpoints: bit for bit on two threads, the thread count they record, and damaged or
// foreign files refused with an error naming them (never an allocation the file cannot back).
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <random>

#include "dem_fixtures.hpp"
#include "pb/core/error.hpp"
#include "support/temp_dir.hpp"

namespace {
using namespace pb::dem;
using namespace pb::dem::test;

/// 900 spheres and 300 two-sphere clumps (1,500 elements: above the engine's one-thread
/// limit, and enough bodies to be sorted in space every 20 builds) on a lattice, each thrown
/// in a random direction at 0.5 m/s: contacts come and go between every two builds.
Scenario agitated_bed(double radius = 0.5e-3) {
  Interaction in;
  in.restitution = 0.3;
  in.friction = 0.5;
  in.rolling_friction = 0.05;
  Scenario s = base_scenario(in, radius);
  s.gravity = {0, 0, -9.81};
  s.rayleigh_fraction = 0.2;
  s.shapes.push_back(clump_shape("pair", {{Eigen::Vector3d(-0.25e-3, 0, 0), 0.4e-3}, {Eigen::Vector3d(0.25e-3, 0, 0), 0.4e-3}}));
  s.walls.push_back(box_wall({0, 0, 0}, {15.5e-3, 15.5e-3, 40e-3}));
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const double pitch = 1.4e-3;
  for (int k = 0; k < 1200; ++k) {
    const Eigen::Vector3d x((1.0 + k % 10) * pitch, (1.0 + (k / 10) % 10) * pitch, (1.0 + k / 100) * pitch);
    const Eigen::Vector3d v = 0.5 * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    s.particles.push_back(ball(x, v, k % 4 == 0 ? 1 : 0));
  }
  return s;
}

struct Threads {
  explicit Threads(int n) : previous(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~Threads() { omp_set_num_threads(previous); }
  int previous;
};

// The force sums run in the threads' shares made at the last neighbour build; a resume that
// made them anew from the contacts at the checkpoint summed in another order.
TEST(Checkpoint, ResumeOnTwoThreadsIsBitForBit) {
  const Threads two(2);
  pb::test::TempDir dir;
  Simulation whole(agitated_bed());
  for (int i = 0; i < 3000; ++i) whole.step();
  ASSERT_GT(whole.elements().size(), 512u);
  ASSERT_GT(whole.stats().neighbour_builds, 2 * 20);  // spatial sorts before and after the checkpoint
  Simulation first(agitated_bed());
  for (int i = 0; i < 1500; ++i) first.step();
  first.save_checkpoint(dir / "ck.bin");
  EXPECT_EQ(checkpoint_threads(dir / "ck.bin"), 2);
  Simulation second(agitated_bed());
  second.load_checkpoint(dir / "ck.bin");
  for (int i = 0; i < 1500; ++i) second.step();
  expect_identical(whole, second);
}

// The shares are those of the configured thread count; how many threads compute them (the
// engine drops to fewer while another process holds a core) does not change a bit.
TEST(Checkpoint, TheThreadsInUseDoNotChangeTheResult) {
  const Threads two(2);
  Simulation fixed(agitated_bed()), varied(agitated_bed());
  fixed.set_threads_in_use(2);
  for (int block = 0; block < 12; ++block) {
    varied.set_threads_in_use(block % 3 == 1 ? 1 : block % 3 == 2 ? 0 : 2);
    for (int i = 0; i < 250; ++i) {
      fixed.step();
      varied.step();
    }
  }
  EXPECT_GT(varied.stats().steps_on_fewer_threads, 900);
  expect_identical(fixed, varied);
}

/// 1,500 plain spheres rained onto a floor (a factory, over 0.03 s) that spreads them past
/// the domain's sides, where they are lost: insertions, losses and neighbour builds, and
/// between them steps that drift in the force pass.
Scenario sphere_rain() {
  Interaction in;
  in.restitution = 0.3;
  in.friction = 0.5;
  in.rolling_friction = 0.05;
  Scenario s = base_scenario(in);
  s.gravity = {0, 0, -9.81};
  s.rayleigh_fraction = 0.2;
  s.walls.push_back(plane_wall({0, 0, 0}, {0, 0, 1}));
  s.domain = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, -1e-3), Eigen::Vector3d(12e-3, 12e-3, 30e-3));
  Factory f;
  f.count = 1500;
  f.region_min = {2e-3, 2e-3, 2e-3};
  f.region_max = {10e-3, 10e-3, 12e-3};
  f.velocity = {0, 0, -0.5};
  s.factories.push_back(f);
  return s;
}

// The drift in the force pass is an exact shortcut: the same steps with the drift on its own
// give every bit again, on two threads, through insertions and losses.
TEST(Checkpoint, TheDriftInTheForcePassChangesNoBit) {
  const Threads two(2);
  Simulation fused(sphere_rain()), apart(sphere_rain());
  apart.set_drift_in_force_pass(false);
  for (int i = 0; i < 6000; ++i) {
    fused.step();
    apart.step();
  }
  ASSERT_GT(fused.elements().size(), 512u);  // above the one-thread limit
  EXPECT_GT(fused.stats().inserted, 900);
  EXPECT_GT(fused.stats().lost, 0);
  EXPECT_EQ(fused.stats().lost, apart.stats().lost);
  EXPECT_EQ(fused.stats().neighbour_builds, apart.stats().neighbour_builds);
  EXPECT_GT(fused.steps_drifted_in_force_pass(), 3000);
  EXPECT_EQ(apart.steps_drifted_in_force_pass(), 0);

  expect_identical(fused, apart);
}

TEST(Checkpoint, ASpherePourResumesBitForBitOnTwoThreads) {
  const Threads two(2);
  pb::test::TempDir dir;
  Simulation whole(sphere_rain());
  for (int i = 0; i < 6000; ++i) whole.step();
  Simulation first(sphere_rain());
  for (int i = 0; i < 3000; ++i) first.step();
  first.save_checkpoint(dir / "ck.bin");
  Simulation second(sphere_rain());
  second.load_checkpoint(dir / "ck.bin");
  for (int i = 0; i < 3000; ++i) second.step();
  EXPECT_GT(second.steps_drifted_in_force_pass(), 1000);
  expect_identical(whole, second);
}

TEST(Checkpoint, AResumeWithoutThreadsTakesTheCheckpointsCount) {
  pb::test::TempDir dir;
  {
    const Threads two(2);
    Simulation sim(agitated_bed());
    sim.step();
    sim.save_checkpoint(dir / "ck.bin");
  }
  const Threads one(1);
  choose_resume_threads(dir / "ck.bin", 0, "test");
  EXPECT_EQ(omp_get_max_threads(), 2);
  omp_set_num_threads(1);
  choose_resume_threads(dir / "ck.bin", 1, "test");  // asked for: kept (with a warning)
  EXPECT_EQ(omp_get_max_threads(), 1);
}

std::string load_error(const Scenario& s, const std::filesystem::path& file) {
  Simulation sim(s);
  try {
    sim.load_checkpoint(file);
  } catch (const pb::Error& e) {
    return e.what();
  }
  return "";
}

/// The checkpoint's bytes with its payload checksum made right again (a forged file).
std::string rehash(std::string bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t k = 40; k < bytes.size(); ++k) h = (h ^ static_cast<unsigned char>(bytes[k])) * 1099511628211ull;
  std::memcpy(bytes.data() + 16, &h, 8);
  return bytes;
}

TEST(Checkpoint, DamagedOrForeignFilesAreRefused) {
  pb::test::TempDir dir;
  Simulation sim(agitated_bed());
  for (int i = 0; i < 200; ++i) sim.step();
  ASSERT_GT(sim.bodies().size(), 10u);
  sim.save_checkpoint(dir / "ck.bin");
  const std::string good = pb::test::read_text(dir / "ck.bin");
  auto error_for = [&](const std::string& bytes, const Scenario& s = agitated_bed()) {
    pb::test::write_text(dir / "bad.bin", bytes);
    return load_error(s, dir / "bad.bin");
  };
  EXPECT_EQ(error_for(good), "");
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  EXPECT_NE(error_for(flipped).find("damaged (its checksum"), std::string::npos) << error_for(flipped);
  EXPECT_NE(error_for(good.substr(0, good.size() / 2)).find("truncated"), std::string::npos);
  EXPECT_NE(error_for(good.substr(0, 20)).find("truncated"), std::string::npos);
  EXPECT_NE(error_for(good + "x").find("bytes appended"), std::string::npos);
  EXPECT_NE(error_for(good, agitated_bed(0.45e-3)).find("another scenario"), std::string::npos);
  // Payload: t, step, RunStats, next_id, rebuild flag, then the body ids (count, values)
  // and shapes (count, values).
  const std::size_t ids = 40 + 8 + 8 + sizeof(RunStats) + 8 + 1, nb = sim.bodies().size();
  std::string huge = good;
  const std::uint64_t claim = 1ull << 33;
  std::memcpy(huge.data() + ids, &claim, 8);
  const std::string e1 = error_for(rehash(huge));
  EXPECT_NE(e1.find("corrupt (a size at byte"), std::string::npos) << e1;
  std::string shape = good;
  const int bad_shape = 1000000;
  std::memcpy(shape.data() + ids + 8 + 8 * nb + 8, &bad_shape, 4);
  const std::string e2 = error_for(rehash(shape));
  EXPECT_NE(e2.find("a body's shape is not in the scenario"), std::string::npos) << e2;
  for (const std::string& e : {e1, e2}) EXPECT_NE(e.find("bad.bin"), std::string::npos) << e;
}

}  // namespace
