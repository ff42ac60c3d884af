// The rotating drum: the free-surface fit on a bed of known slope, a small drum end to end
// through the CLI (a binary bed: the segregation indices), and resume bit for bit on two threads.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "pb/core/csv.hpp"
#include "pb/lab/drum.hpp"
#include "support/bead_configs.hpp"
#include "support/temp_dir.hpp"

namespace pb::lab {
namespace {

nlohmann::json read_json(const std::filesystem::path& p) { return nlohmann::json::parse(test::read_text(p)); }

/// Spheres on a cubic lattice filling the drum's cross-section below z = c + tan(angle) x.
void lattice_bed(double R, double length, double angle_deg, double c, double d, std::vector<Sphere>& s,
                 std::vector<double>& vol) {
  const double k = std::tan(angle_deg * std::numbers::pi / 180);
  for (double x = -R + d / 2; x < R; x += d)
    for (double z = -R + d / 2; z < R; z += d)
      for (double y = d / 2; y < length; y += d)
        if (x * x + z * z < (R - d / 2) * (R - d / 2) && z < c + k * x)
          s.push_back({Eigen::Vector3d(x, y, z), d / 2}), vol.push_back(std::numbers::pi / 6 * d * d * d);
}

TEST(DrumSurface, FitRecoversTheSlopeOfASyntheticBed) {
  for (const double angle : {25.0, 38.0}) {
    std::vector<Sphere> s;
    std::vector<double> vol;
    const double R = 0.02, L = 0.008, d = 1e-3;
    lattice_bed(R, L, angle, -0.003, d, s, vol);
    DrumSurfaceSpec spec;
    spec.cell = 2 * d;
    const DrumSurface m = measure_drum_surface(s, vol, R, L, spec);
    ASSERT_TRUE(m.valid);
    EXPECT_NEAR(m.angle_deg, angle, 1.0) << "lattice at " << angle << " deg";
    EXPECT_GT(m.slope, 0.0);
    EXPECT_GT(m.r2, 0.98);
    EXPECT_NEAR(m.intercept, -0.003, 2 * d);
    spec.cell = 0;  // the default: twice the largest sphere's diameter, here the same 2d
    EXPECT_EQ(measure_drum_surface(s, vol, R, L, spec).angle_deg, m.angle_deg);
  }
  std::vector<Sphere> none;  // an empty drum has no surface
  EXPECT_FALSE(measure_drum_surface(none, {}, 0.02, 0.008, {0.002, 0.5, 0.6}).valid);
}

std::string drum_config(double revolutions, const std::string& size, const std::string& feed) {
  return test::kBinaryBeads2mm + fmt::format("seed: 4\n"
                                             "drum:\n"
                                             "  drum: {{{}, material: perspex}}\n"
                                             "  feed: [{}]\n"
                                             "  fill: 0.45\n"
                                             "  rpm: 30\n"
                                             "  revolutions: {}\n"
                                             "  warmup_revolutions: {}\n"
                                             "  samples_per_revolution: 20\n"
                                             "  settle: {{speed: 0.02, time: 0.03}}\n",
                                             size, feed, revolutions, std::min(0.5, 0.5 * revolutions));
}

const std::string kTwoColours =
    "{shape: bead, material: glass, count: 100}, {shape: bead, material: blue, count: 100}";

// ~270 beads, a turn and a half at 30 rpm: a sloped surface in steady rotation, the mass kept.
TEST(DrumCli, TurningDrumHasADynamicAngleAndMixingIndices) {
  test::TempDir dir;
  test::write_text(dir / "drum.yaml", drum_config(1.5, "diameter: 0.03, length: 0.006", kTwoColours));
  std::string err;
  ASSERT_EQ(test::run_cli("drum " + (dir / "drum.yaml").string() + " --no-progress -o " + (dir / "out").string(), &err), 0)
      << err;
  const auto r = read_json(dir / "out" / "drum.json");
  const double R = 0.015, L = 0.006, bead = 4.0 / 3.0 * std::numbers::pi * 1e-9;
  const long n = r["run"]["inserted"].get<long>();
  EXPECT_NEAR(n * bead, 0.45 * std::numbers::pi * R * R * L * 0.6, 1.5 * bead);  // `fill` set the counts
  EXPECT_EQ(r["run"]["lost"].get<long>(), 0);
  EXPECT_GT(r["rotation_start"].get<double>(), 0.0);
  EXPECT_NEAR(r["period"].get<double>(), 2.0, 1e-12);
  EXPECT_EQ(r["samples"].size(), 30u);
  EXPECT_GE(r["steady_samples"].get<int>(), 19);
  // Frictional beads with rolling friction, three beads between the end walls: a steep
  // surface in rotation (49° here); the bed as filled, before turning, is near flat.
  EXPECT_GT(r["dynamic_angle_deg"].get<double>(), 25.0);
  EXPECT_LT(r["dynamic_angle_deg"].get<double>(), 60.0);
  EXPECT_LT(r["samples"][0]["angle_deg"].get<double>(), 20.0);
  double radial = 0;
  int steady = 0;
  for (const auto& s : r["samples"]) {
    const auto& m = s["materials"];
    ASSERT_TRUE(m.contains("glass") && m.contains("blue"));
    EXPECT_NEAR(m["glass"]["mass_fraction"].get<double>() + m["blue"]["mass_fraction"].get<double>(), 1.0, 1e-12);
    if (s["revolutions"].get<double>() >= 0.5) radial += m["glass"]["radial_index"].get<double>(), ++steady;
  }
  // Identical beads in two colours: the blue fed in last starts on top (a radial index
  // ±0.17 from 1) and turns round with the bed, mixing; on average over the turns, mixed.
  EXPECT_NEAR(radial / steady, 1.0, 0.05);
  for (const char* f : {"drum.png", "drum_section.png", "drum_segregation.png", "particles_final.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
}

// Stopped while turning (off the checkpoint grid) and resumed to the end on two threads:
// the same final state and samples as the run without a stop. ~1,100 beads: above the
// engine's one-thread limit.
TEST(DrumCli, ResumesBitForBitOnTwoThreads) {
  test::TempDir dir;
  const auto cfg = (dir / "drum.yaml").string();
  const std::string size = "diameter: 0.05, length: 0.01", feed = "{shape: bead, material: glass, count: 100}";
  std::string err;
  auto run = [&](double revolutions, const std::string& out, const std::string& extra) {
    test::write_text(cfg, drum_config(revolutions, size, feed));
    return test::run_cli("drum " + cfg + " --threads 2 --no-progress --checkpoint-every 0.02 -o " + (dir / out).string() + extra,
                         &err);
  };
  ASSERT_EQ(run(0.2, "whole", ""), 0) << err;
  ASSERT_EQ(run(0.0731, "split", ""), 0) << err;
  ASSERT_EQ(run(0.2, "split", " --resume"), 0) << err;
  const auto a = read_json(dir / "whole" / "drum.json"), b = read_json(dir / "split" / "drum.json");
  EXPECT_GT(a["run"]["inserted"].get<long>(), 1000);
  EXPECT_EQ(a["samples"], b["samples"]);
  EXPECT_EQ(a["rotation_start"], b["rotation_start"]);
  EXPECT_EQ(test::read_text(dir / "whole" / "particles_final.csv"), test::read_text(dir / "split" / "particles_final.csv"));
}

TEST(DrumCli, BadSectionsAreOneLineErrors) {
  test::TempDir dir;
  std::string err;
  test::write_text(dir / "a.yaml", drum_config(1, "diameter: 0.03, length: 0.006", kTwoColours) + "  fill_time_limit: -1\n");
  EXPECT_EQ(test::run_cli("drum " + (dir / "a.yaml").string() + " --no-progress -o " + (dir / "o").string(), &err), 1);
  EXPECT_NE(err.find("drum.fill_time_limit"), std::string::npos) << err;
  test::write_text(dir / "b.yaml", drum_config(1, "diameter: 0.03, length: 0.006, end_walls: glued", kTwoColours));
  EXPECT_EQ(test::run_cli("drum " + (dir / "b.yaml").string() + " --no-progress -o " + (dir / "o").string(), &err), 1);
  EXPECT_NE(err.find("end_walls"), std::string::npos) << err;
}

}  // namespace
}  // namespace pb::lab
