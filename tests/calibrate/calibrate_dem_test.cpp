// Calibration through the DEM: a tiny heap (a few hundred beads, about a second a run),
// targets made by the engine at a hidden (μ, μr), found again from another start.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "pb/calibrate/calibration.hpp"
#include "pb/lab/lab_config.hpp"
#include "pb/lab/lab_tests.hpp"
#include "support/bead_configs.hpp"
#include "support/calibration_options.hpp"
#include "support/temp_dir.hpp"

namespace pb::calibrate {
namespace {

const std::string kHeap = test::kBeads2mm +
    "seed: 5\n"
    "heap:\n"
    "  box: {width: 0.05, depth: 0.016, height: 0.04, material: perspex}\n"
    "  funnel: {top_diameter: 0.035, outlet_diameter: 0.013, stem_length: 0.004, outlet_height: 0.03}\n"
    "  feed: [{shape: bead, material: glass, mass_rate: 0.05, total_mass: 0.003}]\n"
    "  settle: {speed: 0.01, time: 0.05}\n"
    "  max_time: 2.5\n";

TEST(CalibrateDem, HiddenTruthOnATinyHeap) {
  test::TempDir dir;
  test::write_text(dir / "heap.yaml", kHeap);
  const double mu = 0.6, mu_r = 0.15;  // the hidden truth
  // The "measurement": the engine at the truth, three seeds no evaluation uses.
  const lab::LabConfig lc = lab::load_lab_config(dir / "heap.yaml", "heap");
  double angle = 0, density = 0;
  for (int s = 0; s < 3; ++s) {
    lab::ParameterSet p;
    p.set("interactions[glass,glass].friction", mu).set("interactions[glass,glass].rolling_friction", mu_r);
    p.set("seed", 900000.0 + s);
    lab::RunControl rc;
    rc.threads = 1;
    const auto r = lab::run_lab(lc, p, rc);
    angle += r["angle_of_repose_deg"].get<double>() / 3;
    density += r["bulk_density"].get<double>() / 3;
  }
  const std::string cfg = fmt::format(
      "calibrate:\n"
      "  experiments:\n"
      "    - test: heap\n"
      "      config: heap.yaml\n"
      "      targets:\n"
      "        - {{quantity: angle_of_repose, value: {}, sigma: 1.5}}\n"
      "        - {{quantity: bulk_density, value: {}, sigma: 15}}\n"
      "  parameters:\n"
      "    - {{path: 'interactions[glass,glass].friction', bounds: [0.2, 0.9], start: 0.25}}\n"
      "    - {{path: 'interactions[glass,glass].rolling_friction', bounds: [0.01, 0.3], start: 0.02}}\n"
      "  method: {{strategy: surrogate, initial_design: 6, max_evaluations: 16}}\n"
      "  replicates: 2\n",
      angle, density);
  test::write_text(dir / "cal.yaml", cfg);
  CalibrationConfig c = read_calibration_config(dir / "cal.yaml");
  check_calibration(c);
  const CalibrationResult r = calibrate(c, lab_evaluator(c, std::nullopt, 1), {.out_dir = dir / "out", .progress = false});
  ASSERT_GE(r.best, 0);
  EXPECT_TRUE(r.converged) << r.history.size() << " evaluations";
  EXPECT_LE(r.history.size(), 16u);
  ASSERT_EQ(r.range.size(), 2u);
  EXPECT_LE(r.range[0].lower, mu);
  EXPECT_GE(r.range[0].upper, mu);
  EXPECT_LE(r.range[1].lower, mu_r);
  EXPECT_GE(r.range[1].upper, mu_r);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "calibration.json"));
  RecordProperty("surrogate_evaluations", static_cast<int>(r.history.size()));
  // The direct strategy on the same case, for comparison.
  c.method.strategy = "direct";
  c.method.max_evaluations = 30;
  const CalibrationResult d = calibrate(c, lab_evaluator(c, std::nullopt, 1), test::quiet());
  RecordProperty("direct_evaluations", static_cast<int>(d.history.size()));
  RecordProperty("direct_converged", d.converged ? 1 : 0);
  std::printf("surrogate: %zu evaluations (converged %d); direct LN_BOBYQA: %zu evaluations (converged %d)\n",
              r.history.size(), r.converged, d.history.size(), d.converged);
}

}  // namespace
}  // namespace pb::calibrate
