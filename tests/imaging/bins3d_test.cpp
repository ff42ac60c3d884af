// 3D bin analysis on particle sets with known mixing state.
#include <gtest/gtest.h>

#include <random>

#include "pb/imaging/bins3d.hpp"
#include "pb/core/error.hpp"
#include "support/temp_dir.hpp"

namespace pb::imaging {
namespace {

/// n × n × n particles on a unit lattice in [0, n)³; material from `label(i, j, k)`.
template <class Label>
ParticleSet lattice(int n, Label label) {
  ParticleSet s;
  s.materials = {"BP", "TAED"};
  long id = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) s.particles.push_back({id++, label(i, j, k), Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5), 1.0});
  s.mass_basis = "test";
  return s;
}

Bins3dOptions options(int nx, int ny, int nz) {
  Bins3dOptions o;
  o.bins = {nx, ny, nz};
  o.region = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(40));
  o.min_particles = 1;
  return o;
}

TEST(Bins3d, FullySegregatedGivesLaceyZero) {
  // Left half BP, right half TAED; bins never straddle the interface.
  const auto set = lattice(40, [](int i, int, int) { return i < 20 ? 0 : 1; });
  const auto r = analyse_bins3d(set, options(4, 2, 4));
  const auto& n = r["materials"]["TAED"]["number"];
  EXPECT_NEAR(n["lacey"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(n["cov"].get<double>(), 1.0, 1e-12);  // C ∈ {0, 1}, mean ½
  EXPECT_NEAR(r["materials"]["TAED"]["mass"]["cov"].get<double>(), 1.0, 1e-12);
  // GMMI: TAED's mean x (30) against everyone's (20).
  EXPECT_NEAR(r["materials"]["TAED"]["gmmi"]["x"].get<double>(), 1.5, 1e-12);
  EXPECT_NEAR(r["materials"]["BP"]["gmmi"]["x"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(r["materials"]["BP"]["gmmi"]["z"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(r["bins_used"].get<int>(), 32);
  ASSERT_EQ(r["layers"].size(), 2u);
}

TEST(Bins3d, RandomMixtureGivesLaceyNearOne) {
  std::mt19937_64 rng(11);
  std::bernoulli_distribution coin(0.35);
  const auto set = lattice(40, [&](int, int, int) { return coin(rng) ? 1 : 0; });
  const auto r = analyse_bins3d(set, options(8, 4, 8));  // 256 bins of 250 particles
  const auto& n = r["materials"]["TAED"]["number"];
  EXPECT_NEAR(n["lacey"].get<double>(), 1.0, 0.01);
  EXPECT_NEAR(n["poole"].get<double>(), 1.0, 0.15);
  EXPECT_NEAR(n["s_n"].get<double>(), 1.0, 0.15);
  EXPECT_NEAR(n["s_n_permutation"].get<double>(), 1.0, 0.15);
  EXPECT_NEAR(n["cov_r"].get<double>(), std::sqrt(0.35 * 0.65 / 250) / 0.35, 0.05 * std::sqrt(0.35 * 0.65 / 250) / 0.35);
}

TEST(Bins3d, LayersAcrossTheDepth) {
  // Front layer (y < 10) all TAED, the rest mixed half/half in a checkerboard.
  const auto set = lattice(40, [](int i, int j, int k) { return j < 10 ? 1 : (i + j + k) % 2; });
  const auto r = analyse_bins3d(set, options(4, 4, 4));
  const auto& front = r["layers"][0]["materials"]["TAED"]["number"];
  EXPECT_NEAR(front["mean"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(front["cov"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(r["layers"][2]["materials"]["TAED"]["number"]["mean"].get<double>(), 0.5, 1e-12);
}

TEST(Bins3d, SphereTableGroupsElementsIntoParticles) {
  test::TempDir dir;
  test::write_text(dir / "s.csv",
                   "particle,material,x,y,z,r\n"
                   "0,BP,0.001,0.001,0.001,0.0005\n0,BP,0.002,0.001,0.001,0.0005\n"
                   "1,TAED,0.005,0.001,0.001,0.001\n");
  const auto set = read_particles(dir / "s.csv", {{"BP", 1000}, {"TAED", 2000}});
  ASSERT_EQ(set.particles.size(), 2u);
  EXPECT_NEAR(set.particles[0].position.x(), 0.0015, 1e-15);
  const double v = 4.0 / 3.0 * M_PI * 0.0005 * 0.0005 * 0.0005;
  EXPECT_NEAR(set.particles[0].mass, 2 * v * 1000, 1e-15);
  EXPECT_NEAR(set.particles[1].mass, 8 * v * 2000, 1e-15);
  test::write_text(dir / "bad.csv", "particle,material,x,y,z,r\n0,BP,0.001,nan,0.001,0.0005\n");
  EXPECT_THROW(read_particles(dir / "bad.csv"), Error);
  EXPECT_THROW(parse_bins3("10x0x10", "--bins"), Error);
}

}  // namespace
}  // namespace pb::imaging
