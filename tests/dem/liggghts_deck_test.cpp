// The LIGGGHTS deck says what the scenario says (moduli, pair tables, time step, walls,
// templates, feeds), refuses what LIGGGHTS-PUBLIC cannot do, and its dumps read back; with
// LIGGGHTS present, an exported heap runs and is measured like ours.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>

#include "dem_fixtures.hpp"
#include "pb/core/error.hpp"
#include "pb/dem/liggghts_deck.hpp"
#include "support/liggghts.hpp"
#include "support/temp_dir.hpp"

namespace pb::dem {
namespace {

/// A glass-on-perspex scenario: two materials, one pair law each way, a floor and a feed.
Scenario feed_scenario() {
  Interaction glass{0.4, 0.5, 0.0, 0.0}, wall{0.6, 0.3, 0.0, 0.0};
  Scenario s = test::base_scenario(glass);
  s.materials.set_interaction(0, 1, wall);
  s.gravity = {0, 0, -9.81};
  s.rayleigh_fraction = 0.2;
  s.duration = 0.05;
  s.walls = {test::plane_wall({0, 0, 0}, {0, 0, 1})};
  s.domain = Eigen::AlignedBox3d(Eigen::Vector3d(-0.01, -0.01, -0.001), Eigen::Vector3d(0.01, 0.01, 0.03));
  Factory f;
  f.mass_rate = 0.01;
  f.total_mass = 2e-4;
  f.region_min = {-0.004, -0.004, 0.01};
  f.region_max = {0.004, 0.004, 0.02};
  s.factories = {f};
  return s;
}

/// Total area of a binary STL (read by hand: a two-triangle wall is below the mesh reader's
/// minimum for grains).
double stl_area(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  char header[80];
  std::uint32_t n = 0;
  in.read(header, 80);
  in.read(reinterpret_cast<char*>(&n), 4);
  double area = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    float f[12];
    char attr[2];
    in.read(reinterpret_cast<char*>(f), 48);
    in.read(attr, 2);
    const Eigen::Vector3d a(f[3], f[4], f[5]), b(f[6], f[7], f[8]), c(f[9], f[10], f[11]);
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

TEST(LiggghtsDeck, SaysWhatTheScenarioSays) {
  const Scenario s = feed_scenario();
  pb::test::TempDir dir;
  const DeckReport r = write_liggghts_deck(s, dir / "deck");
  const std::string deck = pb::test::read_text(dir / "deck" / "in.liggghts");
  const double E = 2 * 1e7 * 1.25;  // E = 2G(1 + ν)
  EXPECT_EQ(pb::test::numbers_after(deck, "fix m1", "peratomtype"), (std::vector<double>{E, E}));
  // wall–wall is unset: the defaults (no wall meets a wall).
  EXPECT_EQ(pb::test::numbers_after(deck, "fix m3", "peratomtypepair"), (std::vector<double>{2, 0.4, 0.6, 0.6, 0.5}));
  EXPECT_EQ(pb::test::numbers_after(deck, "fix m4", "peratomtypepair"), (std::vector<double>{2, 0.5, 0.3, 0.3, 0.5}));
  EXPECT_NEAR(pb::test::numbers_after(deck, "timestep", "timestep")[0], resolve_time_step(s), 1e-9 * r.dt);
  EXPECT_EQ(r.steps, static_cast<long>(std::ceil(0.05 / r.dt - 1e-9)));
  EXPECT_EQ(pb::test::numbers_after(deck, "run", "run")[0], r.steps);
  EXPECT_NEAR(pb::test::numbers_after(deck, "fix pt0", "radius constant")[0], 0.5e-3, 1e-15);
  EXPECT_EQ(pb::test::numbers_after(deck, "fix ins0", "massrate")[0], 0.01);
  EXPECT_EQ(pb::test::numbers_after(deck, "fix ins0", "mass")[0], 2e-4);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(deck.find("rolling_friction"), std::string::npos);
  // The floor plane as a mesh across the domain (just inside it), of the wall material.
  EXPECT_NE(deck.find("fix w0 all mesh/surface file walls/wall_0.stl type 2"), std::string::npos);
  EXPECT_NEAR(stl_area(dir / "deck" / "walls" / "wall_0.stl"), 0.02 * 0.02, 1e-3 * 0.02 * 0.02);
  EXPECT_EQ(read_deck_types(dir / "deck"), (std::vector<std::string>{"grain", "wall"}));
}

TEST(LiggghtsDeck, MapsRollingFrictionWithAWarningAndRefusesJkr) {
  Scenario s = feed_scenario();
  Interaction rolling{0.4, 0.5, 0.1, 0.0};
  s.materials.set_interaction(0, 0, rolling);
  pb::test::TempDir dir;
  const DeckReport r = write_liggghts_deck(s, dir / "a");
  ASSERT_EQ(r.warnings.size(), 1u);
  const std::string deck = pb::test::read_text(dir / "a" / "in.liggghts");
  EXPECT_NE(deck.find("# WARNING: rolling friction"), std::string::npos);
  // Doubled between particles (R* = R/2), as against a wall.
  EXPECT_EQ(pb::test::numbers_after(deck, "fix m5", "peratomtypepair"), (std::vector<double>{2, 0.2, 0, 0, 0}));
  Interaction sticky{0.4, 0.5, 0.0, 0.05};
  s.materials.set_interaction(0, 0, sticky);
  try {
    write_liggghts_deck(s, dir / "b");
    FAIL() << "JKR exported";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("interactions[grain,grain]"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "b"));  // nothing written
  s = feed_scenario();
  s.factories[0].size.kind = SizeDistribution::Kind::uniform;
  EXPECT_THROW(write_liggghts_deck(s, dir / "c"), Error);
}

TEST(LiggghtsDeck, DumpsReadBackAndBadOnesAreRefused) {
  pb::test::TempDir dir;
  pb::test::write_text(dir / "d.dump",
                       "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
                       "ITEM: ATOMS id type x y z radius\n7 1 0.1 0.2 0.3 0.001\n"
                       "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
                       "ITEM: ATOMS id type x y z radius\n7 1 0.1 0.2 0.25 0.001\n8 2 0.5 0.5 0.5 0.002\n");
  const auto d = read_liggghts_dump(dir / "d.dump", {"glass", "perspex"});
  ASSERT_EQ(d.size(), 2u);  // the last snapshot
  EXPECT_EQ(d[0].id, 7);
  EXPECT_EQ(d[0].material, "glass");
  EXPECT_DOUBLE_EQ(d[0].sphere.centre.z(), 0.25);
  EXPECT_EQ(d[1].material, "perspex");
  EXPECT_THROW(read_liggghts_dump(dir / "d.dump", {"glass"}), Error);  // type 2 unknown
  pb::test::write_text(dir / "huge.dump", "ITEM: NUMBER OF ATOMS\n1000000000000\nITEM: ATOMS id type x y z radius\n");
  EXPECT_THROW(read_liggghts_dump(dir / "huge.dump", {"glass"}), Error);  // no allocation from a 60-byte file
  pb::test::write_text(dir / "short.dump", "ITEM: NUMBER OF ATOMS\n3\nITEM: ATOMS id type x y z radius\n1 1 0 0 0 0.001\n");
  EXPECT_THROW(read_liggghts_dump(dir / "short.dump", {"glass"}), Error);
}

TEST(LiggghtsDeck, TheExportedFeedRunsInLiggghtsAndReadsBack) {
  const std::string liggghts = pb::test::liggghts_command();
  if (liggghts.empty()) GTEST_SKIP() << "no LIGGGHTS (set PB_LIGGGHTS or run scripts/liggghts_compare.sh once)";
  const Scenario s = feed_scenario();
  pb::test::TempDir dir;
  write_liggghts_deck(s, dir / "deck");
  const std::string cmd = "cd " + (dir / "deck").string() + " && " + liggghts + " -in in.liggghts -log log.txt >out.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << pb::test::read_text(dir / "deck" / "out.txt");
  const auto spheres = read_liggghts_dump(dir / "deck" / "final.dump", read_deck_types(dir / "deck"));
  // The whole feed went in (a 1 mm glass bead is 1.31 mg: 152 of them in 0.2 g), and lies on
  // or above the floor inside the domain after 50 ms of fall.
  const double bead = 2500 * 4.0 / 3.0 * M_PI * 0.125e-9;
  EXPECT_NEAR(static_cast<double>(spheres.size()), std::floor(2e-4 / bead), 2.0);
  for (const auto& d : spheres) {
    EXPECT_EQ(d.material, "grain");
    EXPECT_GT(d.sphere.centre.z(), 0.4e-3);
    EXPECT_LT(d.sphere.centre.z(), 0.02);
  }
}

}  // namespace
}  // namespace pb::dem
