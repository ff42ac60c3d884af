// Factories with a size distribution: the inserted population follows it (Kolmogorov–Smirnov
// at 1 %, by number and by mass), clumps keep their shape with mass ∝ s³ and inertia ∝ s⁵,
// and a mass-rate factory books the actual masses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dem_fixtures.hpp"
#include "pb/core/config_node.hpp"
#include "pb/core/error.hpp"
#include "pb/dem/run.hpp"
#include "pb/dem/state_tables.hpp"
#include "support/temp_dir.hpp"

namespace {
using namespace pb::dem;
using namespace pb::dem::test;

/// sup |F_empirical − F| of weighted samples (weights: 1 by number, s³ by mass), and the
/// effective sample size (Σw)²/Σw² for the critical value.
std::pair<double, double> ks_statistic(std::vector<double> s, const SizeDistribution& d, bool by_mass) {
  std::sort(s.begin(), s.end());
  double total = 0, total2 = 0;
  for (double x : s) {
    const double w = by_mass ? x * x * x : 1.0;
    total += w, total2 += w * w;
  }
  double acc = 0, worst = 0;
  for (double x : s) {
    const double w = by_mass ? x * x * x : 1.0;
    worst = std::max(worst, std::abs(acc / total - d.cdf(x)));
    acc += w;
    worst = std::max(worst, std::abs(acc / total - d.cdf(x)));
  }
  return {worst, total * total / total2};
}

/// Critical value of the KS statistic at 1 % for n samples.
double ks_critical_1pc(double n) { return 1.628 / std::sqrt(n); }

SizeDistribution from_yaml(const std::string& yaml) {
  pb::test::TempDir dir;
  pb::test::write_text(dir / "d.yaml", yaml);
  return read_size_distribution(pb::ConfigNode(pb::read_config_file(dir / "d.yaml"), "d.yaml", "", dir.path()).need("size"));
}

/// The scales of every body a count factory of 2,000 two-sphere clumps inserts into a wide box.
/// At 1 % a correct sampler still fails one population in a hundred: over seeds 1–8 the
/// table case's KS statistic is 0.012–0.024 except for seed 7 (0.037 against 0.036).
std::vector<double> inserted_scales(const SizeDistribution& d, Simulation** keep = nullptr, unsigned long seed = 1) {
  Interaction in;
  Scenario s = base_scenario(in, 0.5e-3);
  s.seed = seed;
  s.gravity = Eigen::Vector3d::Zero();
  s.shapes.push_back(clump_shape("duo", {{Eigen::Vector3d(-0.3e-3, 0, 0), 0.4e-3}, {Eigen::Vector3d(0.3e-3, 0, 0), 0.4e-3}}));
  Factory f;
  f.shape = 1;
  f.count = 2000;
  f.region_min = {0, 0, 0};
  f.region_max = {0.06, 0.06, 0.06};
  f.size = d;
  s.factories.push_back(f);
  auto* sim = new Simulation(std::move(s));
  sim->step();
  EXPECT_EQ(sim->bodies().size(), 2000u);
  std::vector<double> out = sim->bodies().scale;
  if (keep) *keep = sim;
  else delete sim;
  return out;
}

TEST(SizeDistribution, InsertedPopulationsPassKolmogorovSmirnov) {
  for (const char* yaml : {"{distribution: uniform, min: 0.8, max: 1.2}",
                           "{distribution: normal, mean: 1.0, std: 0.1}",
                           "{distribution: lognormal, mean: 1.0, std: 0.15, min: 0.7, max: 1.5}",
                           "{distribution: table, table: [[0.857, 0], [0.93, 0.4], [1.0, 1]]}",
                           "{distribution: uniform, min: 0.857, max: 1.0, by: mass}",
                           "{distribution: normal, mean: 1.0, std: 0.2, by: mass}",
                           "{distribution: table, table: [[0.6, 0], [0.8, 0.2], [1.2, 1]], by: mass}"}) {
    const SizeDistribution d = from_yaml(std::string("size: ") + yaml);
    const auto s = inserted_scales(d);
    const auto [ks, n] = ks_statistic(s, d, d.by_mass);
    EXPECT_LT(ks, ks_critical_1pc(n)) << yaml << ": KS " << ks << " over " << n << " effective samples";
    // The same population judged the other way round fails: by-mass sampling skews the count.
    if (d.by_mass) {
      const auto [ks_number, n_number] = ks_statistic(s, d, false);
      EXPECT_GT(ks_number, ks_critical_1pc(n_number)) << yaml;
    }
    for (double x : s) {
      EXPECT_GE(x, d.lowest()) << yaml;
      EXPECT_LE(x, d.highest()) << yaml;
    }
  }
}

TEST(SizeDistribution, ClumpsKeepTheirShapeWithMassAndInertiaScaled) {
  Simulation* sim = nullptr;
  inserted_scales(from_yaml("size: {distribution: uniform, min: 0.5, max: 2}"), &sim);
  const std::unique_ptr<Simulation> owner(sim);
  const auto& b = sim->bodies();
  const auto& e = sim->elements();
  const Shape& duo = sim->scenario().shapes[1];
  const double m1 = 2500.0 * duo.volume;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double s = b.scale[i];
    EXPECT_NEAR(b.mass[i], m1 * s * s * s, 1e-12 * m1 * s * s * s);
    EXPECT_NEAR(b.inertia[i].x(), 2500.0 * duo.inertia.x() * std::pow(s, 5), 1e-9 * 2500.0 * duo.inertia.x() * std::pow(s, 5));
  }
  for (std::size_t k = 0; k + 1 < e.size(); k += 2) {
    const double s = b.scale[e.body[k]];
    EXPECT_DOUBLE_EQ(e.r[k], 0.4e-3 * s);
    EXPECT_NEAR((e.x[k] - e.x[k + 1]).norm(), 0.6e-3 * s, 1e-12);  // the arm scales too
  }
}

// A heap's final state feeds `vibrate` through the particles CSV: the sizes must survive it.
TEST(SizeDistribution, ScalesSurviveTheParticlesTable) {
  Simulation* sim = nullptr;
  inserted_scales(from_yaml("size: {distribution: normal, mean: 1, std: 0.1}"), &sim);
  const std::unique_ptr<Simulation> owner(sim);
  pb::test::TempDir dir;
  write_particles_csv(dir / "p.csv", *sim);
  const auto back = read_particles_csv(dir / "p.csv", sim->scenario());
  ASSERT_EQ(back.size(), sim->bodies().size());
  for (std::size_t i = 0; i < back.size(); ++i) EXPECT_EQ(back[i].scale, sim->bodies().scale[i]);
}

TEST(SizeDistribution, MassRateFactoryBooksTheActualMasses) {
  Interaction in;
  Scenario s = base_scenario(in, 0.5e-3);
  s.gravity = Eigen::Vector3d::Zero();
  Factory f;
  const double m1 = 2500.0 * s.shapes[0].volume;
  f.mass_rate = 200 * m1;  // kg/s: 200 unit-size spheres per second
  f.total_mass = 60 * m1;
  f.region_min = {0, 0, 0};
  f.region_max = {0.05, 0.05, 0.05};
  f.size = from_yaml("size: {distribution: uniform, min: 0.6, max: 1.4}");
  s.factories.push_back(f);
  Simulation sim(std::move(s));
  sim.run_until(0.1);
  double placed = 0;
  for (double m : sim.bodies().mass) placed += m;
  EXPECT_DOUBLE_EQ(sim.factory_mass(0), placed);
  EXPECT_NEAR(placed, 20 * m1, 1.5 * 1.4 * 1.4 * 1.4 * m1);  // the rate, within one body
  sim.run_until(0.6);
  placed = 0;
  for (double m : sim.bodies().mass) placed += m;
  EXPECT_LE(placed, 60 * m1 * (1 + 1e-9));
  EXPECT_GT(placed, 60 * m1 - 1.4 * 1.4 * 1.4 * m1);  // stopped only when the next body would not fit
  EXPECT_TRUE(sim.factories_done());
}

TEST(SizeDistribution, BadSpecificationsNameTheKey) {
  auto error_of = [](const std::string& yaml) {
    try {
      from_yaml("size: " + yaml);
    } catch (const pb::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("{distribution: gamma}").find("size.distribution"), std::string::npos);
  EXPECT_NE(error_of("{distribution: uniform, min: 1.2, max: 0.8}").find("size.max"), std::string::npos);
  EXPECT_NE(error_of("{distribution: normal, mean: 1, std: 0.1, min: 2, max: 3}").find("holds only"), std::string::npos);
  EXPECT_NE(error_of("{distribution: table, table: [[1, 0], [0.9, 1]]}").find("scales must increase"), std::string::npos);
  EXPECT_NE(error_of("{distribution: table, table: [[0.9, 0.1], [1, 1]]}").find("from 0"), std::string::npos);
  EXPECT_NE(error_of("{distribution: uniform, min: 0.1, max: 2, by: mass}").find("max/min"), std::string::npos);
  EXPECT_NE(error_of("{distribution: fixed, mean: 1, std: 0.1}").find("size.std"), std::string::npos);
}

TEST(SizeDistribution, SmallestBodiesSetTheTimeStep) {
  Interaction in;
  Scenario s = base_scenario(in, 0.5e-3);
  s.rayleigh_fraction = 0.2;
  Factory f;
  f.count = 1;
  f.region_min = {0, 0, 0};
  f.region_max = {0.01, 0.01, 0.01};
  s.factories.push_back(f);
  const double dt1 = resolve_time_step(s);
  s.factories[0].size = from_yaml("size: {distribution: uniform, min: 0.5, max: 1.5}");
  EXPECT_NEAR(resolve_time_step(s), 0.5 * dt1, 1e-15);
  EXPECT_DOUBLE_EQ(largest_element_radius(s), 1.5 * 0.5e-3);
}

}  // namespace
