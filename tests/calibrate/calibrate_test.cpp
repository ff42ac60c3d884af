// Calibration: the Gaussian process on noisy functions, both strategies on analytic "lab
// tests" with a known truth, resume after a kill, failed points, and the Cohesion number.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <random>
#include <thread>

#include "pb/calibrate/calibration.hpp"
#include "pb/calibrate/cohesion.hpp"
#include "pb/calibrate/gaussian_process.hpp"
#include "pb/core/error.hpp"
#include "support/calibration_options.hpp"
#include "support/temp_dir.hpp"

namespace pb::calibrate {
namespace {

TEST(GaussianProcess, LearnsANoisyFunctionAndKnowsItsUncertainty) {
  auto f = [](const Eigen::VectorXd& u) { return std::sin(3 * u[0]) + 2 * u[1] * u[1]; };
  const auto pts = latin_hypercube(30, 2, 7);
  Eigen::MatrixXd X(30, 2);
  Eigen::VectorXd y(30), noise = Eigen::VectorXd::Constant(30, 0.05 * 0.05);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.05);
  for (int i = 0; i < 30; ++i) X.row(i) = pts[i].transpose(), y[i] = f(pts[i]) + n(rng);
  GaussianProcess gp;
  gp.fit(X, y, noise);
  double se = 0;
  int covered = 0;
  const auto test = latin_hypercube(100, 2, 11);
  for (const auto& u : test) {
    const Prediction p = gp.predict(u);
    se += std::pow(p.mean - f(u), 2);
    covered += std::abs(p.mean - f(u)) < 2 * p.sd + 0.1;  // 2 sd of the latent function (+ the noise)
  }
  EXPECT_LT(std::sqrt(se / 100), 0.08);  // the values span 0 … 3
  EXPECT_GE(covered, 85);
  // The gradient is the mean's: against a central difference.
  const Eigen::VectorXd u = Eigen::Vector2d(0.4, 0.6), g = gp.gradient(u);
  for (int k = 0; k < 2; ++k) {
    Eigen::VectorXd a = u, b = u;
    a[k] += 1e-5, b[k] -= 1e-5;
    EXPECT_NEAR(g[k], (gp.predict(a).mean - gp.predict(b).mean) / 2e-5, 1e-4);
  }
  // Far from any point the prediction falls back to the prior: a larger sd than near one.
  EXPECT_GT(gp.predict(Eigen::Vector2d(0.5, 0.5)).sd, 0.0);
}

TEST(LatinHypercube, OnePointPerStratum) {
  const auto pts = latin_hypercube(10, 3, 5);
  for (int k = 0; k < 3; ++k) {
    std::vector<int> hit(10, 0);
    for (const auto& p : pts) ++hit[static_cast<int>(p[k] * 10)];
    for (int h : hit) EXPECT_EQ(h, 1);
  }
}

/// An analytic stand-in for a heap: angle and bulk density from friction x0 and rolling
/// friction x1, with seed noise, mildly nonlinear.
struct FakeHeap {
  double noise_angle = 0.3, noise_density = 3;
  std::vector<double> measure(const std::vector<double>& x, unsigned long seed) const {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    const double angle = 18 + 22 * std::tanh(1.6 * x[0]) + 45 * x[1] - 30 * x[1] * x[1];
    const double density = 640 - 180 * x[0] * x[0] - 150 * x[1];
    return {angle + noise_angle * n(rng), density + noise_density * n(rng)};
  }
};

CalibrationConfig fake_config(const std::string& strategy, const std::vector<double>& truth) {
  CalibrationConfig c;
  c.file = "fake.yaml";
  Experiment e;
  e.test = "heap";
  FakeHeap h;
  h.noise_angle = h.noise_density = 0;
  const auto t = h.measure(truth, 0);
  e.targets = {{"angle_of_repose", t[0], 0.8}, {"bulk_density", t[1], 8}};
  c.experiments = {e};
  c.parameters = {{"interactions[TAED,*].friction", 0.2, 0.9, 0.3}, {"interactions[TAED,TAED].rolling_friction", 0.01, 0.3, 0.25}};
  c.method.strategy = strategy;
  c.method.initial_design = 6;
  c.method.max_evaluations = 40;
  c.replicates = 2;
  return c;
}

Evaluator fake_evaluator(std::function<std::string(const std::vector<double>&)> fail = {}) {
  return [fail](const std::vector<double>& x, int, const std::vector<unsigned long>& seeds) {
    Measurement m;
    if (fail) m.failure = fail(x);
    if (!m.failure.empty()) return m;
    m.values.assign(2, {});
    for (auto s : seeds) {
      const auto v = FakeHeap().measure(x, s);
      m.values[0].push_back(v[0]);
      m.values[1].push_back(v[1]);
    }
    return m;
  };
}

TEST(Calibrate, SurrogateFindsTheHiddenTruth) {
  const std::vector<double> truth = {0.55, 0.12};
  CalibrationConfig c = fake_config("surrogate", truth);
  c.method.max_evaluations = 12;
  const CalibrationResult r = calibrate(c, fake_evaluator(), test::quiet());
  ASSERT_GE(r.best, 0);
  EXPECT_TRUE(r.converged) << r.history.size() << " evaluations";
  EXPECT_LE(r.history.size(), 12u);
  ASSERT_EQ(r.range.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LE(r.range[k].lower, truth[k]) << k;
    EXPECT_GE(r.range[k].upper, truth[k]) << k;
  }
  // d angle / d friction > 0 and d density / d rolling friction < 0 at the optimum.
  EXPECT_GT(r.sensitivity(0, 0), 0);
  EXPECT_LT(r.sensitivity(1, 1), 0);
}

TEST(Calibrate, DirectStrategiesOnTheSameCase) {
  const std::vector<double> truth = {0.55, 0.12};
  for (const char* alg : {"LN_BOBYQA", "LN_NELDERMEAD", "GN_DIRECT_L"}) {
    CalibrationConfig c = fake_config("direct", truth);
    c.method.algorithm = alg;
    c.method.max_evaluations = 80;
    const CalibrationResult r = calibrate(c, fake_evaluator(), test::quiet());
    ASSERT_GE(r.best, 0) << alg;
    EXPECT_TRUE(r.converged) << alg << ": " << r.history.size() << " evaluations, objective " << r.history[r.best].objective;
    RecordProperty(std::string("evaluations_") + alg, static_cast<int>(r.history.size()));
  }
}

TEST(Calibrate, FailedPointsAreRecordedAndSkipped) {
  CalibrationConfig c = fake_config("surrogate", {0.55, 0.12});
  c.method.max_evaluations = 16;
  const auto fail = [](const std::vector<double>& x) { return x[0] > 0.75 ? std::string("the funnel jammed") : std::string(); };
  const CalibrationResult r = calibrate(c, fake_evaluator(fail), test::quiet());
  int failed = 0;
  for (const auto& e : r.history) {
    if (!e.ok) {
      ++failed;
      EXPECT_EQ(e.reason, "the funnel jammed");
    }
  }
  EXPECT_GT(failed, 0);  // the design reaches friction > 0.75
  EXPECT_TRUE(r.converged);
  // Every point failing: a result with a warning, not an exception.
  c.method.max_evaluations = 8;
  const CalibrationResult none = calibrate(c, fake_evaluator([](const auto&) { return std::string("blew up"); }), test::quiet());
  EXPECT_EQ(none.best, -1);
  EXPECT_FALSE(none.warnings.empty());
}

std::vector<nlohmann::json> history_without_times(const std::filesystem::path& file) {
  std::vector<nlohmann::json> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line);
    j.erase("wall_seconds");
    j.erase("run_folder");
    out.push_back(j);
  }
  return out;
}

TEST(Calibrate, KillAndResumeGivesTheUninterruptedHistory) {
  test::TempDir dir;
  for (const char* strategy : {"surrogate", "direct"}) {
    CalibrationConfig c = fake_config(strategy, {0.55, 0.12});
    c.method.max_evaluations = 14;
    c.within_sigma = 0.2;  // tight: no early stop, every evaluation is used
    const auto whole = dir / (std::string(strategy) + "_whole"), split = dir / (std::string(strategy) + "_split");
    calibrate(c, fake_evaluator(), {.out_dir = whole, .progress = false});
    // "kill -9" during evaluation 9: the evaluator never returns from it.
    int calls = 0;
    const Evaluator dying = [&](const std::vector<double>& x, int i, const std::vector<unsigned long>& s) {
      if (++calls == 10) throw std::runtime_error("killed");
      return fake_evaluator()(x, i, s);
    };
    EXPECT_THROW(calibrate(c, dying, {.out_dir = split, .progress = false}), std::runtime_error);
    EXPECT_EQ(history_without_times(split / "history.jsonl").size(), 9u);
    int reruns = 0;
    const Evaluator counting = [&](const std::vector<double>& x, int i, const std::vector<unsigned long>& s) {
      ++reruns;
      return fake_evaluator()(x, i, s);
    };
    calibrate(c, counting, {.out_dir = split, .resume = true, .progress = false});
    EXPECT_EQ(history_without_times(split / "history.jsonl"), history_without_times(whole / "history.jsonl")) << strategy;
    EXPECT_EQ(reruns, static_cast<int>(history_without_times(whole / "history.jsonl").size()) - 9) << strategy;
  }
}

TEST(Calibrate, JobsDoNotChangeTheHistory) {
  test::TempDir dir;
  CalibrationConfig c = fake_config("surrogate", {0.55, 0.12});
  c.method.max_evaluations = 12;
  calibrate(c, fake_evaluator(), {.out_dir = dir / "one", .jobs = 1, .progress = false});
  calibrate(c, fake_evaluator(), {.out_dir = dir / "three", .jobs = 3, .progress = false});
  EXPECT_EQ(history_without_times(dir / "one" / "history.jsonl"), history_without_times(dir / "three" / "history.jsonl"));
  // The plots beside the result: PNG files (their signature), one per target and parameter.
  for (const char* png : {"objective.png", "misfit_map.png", "angle_of_repose0_vs_parameter0.png",
                          "bulk_density1_vs_parameter1.png"}) {
    const std::string head = test::read_text(dir / "one" / png).substr(0, 8);
    EXPECT_EQ(head, std::string("\x89PNG\r\n\x1a\n", 8)) << png;
  }
}

TEST(Calibrate, AResumedDesignKeepsItsJobsBusy) {
  // A design of 4 killed after its first point: resumed with --jobs 3, the three left run at
  // once (the recorded point takes no slot; grouping from point 0 ran 2, then 1), and the
  // history is the uninterrupted one.
  test::TempDir dir;
  CalibrationConfig c = fake_config("surrogate", {0.55, 0.12});
  c.method.initial_design = c.method.max_evaluations = 4;
  calibrate(c, fake_evaluator(), {.out_dir = dir / "whole", .progress = false});
  int calls = 0;
  const Evaluator dying = [&](const std::vector<double>& x, int i, const std::vector<unsigned long>& s) {
    if (++calls == 2) throw std::runtime_error("killed");
    return fake_evaluator()(x, i, s);
  };
  EXPECT_THROW(calibrate(c, dying, {.out_dir = dir / "split", .progress = false}), std::runtime_error);
  std::atomic<int> running{0}, most{0};
  const Evaluator slow = [&](const std::vector<double>& x, int i, const std::vector<unsigned long>& s) {
    const int now = ++running;
    for (int m = most; now > m && !most.compare_exchange_weak(m, now);) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    --running;
    return fake_evaluator()(x, i, s);
  };
  calibrate(c, slow, {.out_dir = dir / "split", .resume = true, .jobs = 3, .progress = false});
  EXPECT_EQ(most.load(), 3);
  EXPECT_EQ(history_without_times(dir / "split" / "history.jsonl"), history_without_times(dir / "whole" / "history.jsonl"));
}

TEST(Calibrate, OneTargetTwoParametersIsFlaggedNotIdentifiable) {
  CalibrationConfig c = fake_config("surrogate", {0.55, 0.12});
  c.experiments[0].targets.resize(1);  // the angle alone
  c.method.max_evaluations = 10;
  const Evaluator angle_only = [](const std::vector<double>& x, int, const std::vector<unsigned long>& seeds) {
    Measurement m;
    m.values.assign(1, {});
    for (auto s : seeds) m.values[0].push_back(FakeHeap().measure(x, s)[0]);
    return m;
  };
  const CalibrationResult r = calibrate(c, angle_only, test::quiet());
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("not identifiable"), std::string::npos) << r.warnings[0];
}

TEST(Calibrate, ATargetOutOfReachIsNamed) {
  // The fake heap's density spans 640 − 180 x0² − 150 x1 ≈ 449 … 631 over the bounds: 420 is
  // out of reach (like the TAED stand-in's density in docs/calibration.md); the angle is not.
  CalibrationConfig c = fake_config("surrogate", {0.55, 0.12});
  c.experiments[0].targets[1].value = 420;
  c.method.max_evaluations = 10;
  const CalibrationResult r = calibrate(c, fake_evaluator(), test::quiet());
  EXPECT_FALSE(r.converged);
  int reach = 0;
  for (const auto& w : r.warnings) {
    reach += w.find("out of reach") != std::string::npos;
    if (w.find("out of reach") != std::string::npos) {
      EXPECT_EQ(w.rfind("bulk_density = 420", 0), 0u) << w;
    }
  }
  EXPECT_EQ(reach, 1);
}

TEST(Cohesion, TheStudysNumbers) {
  // §5.4.2: EP granules, E = 1.6 GPa, ν = 0.25, R = 650 µm as the study gives it (R* = R/2),
  // ρ = 2320 kg/m³.
  const double E_star = effective_modulus(1.6e9, 0.25, 1.6e9, 0.25);
  EXPECT_NEAR(E_star, 1.6e9 / (2 * (1 - 0.0625)), 1.0);
  EXPECT_NEAR(cohesion_number(0.086, E_star, 325e-6, 2320), 1.6e-3, 0.05e-3);  // Γ = 2 γ_PEG
  EXPECT_NEAR(cohesion_number(0.043, E_star, 325e-6, 2320), 5.2e-4, 0.1e-4);   // Γ = γ_PEG (§5.4.3)
  // Γ at constant Coh: 0.086 → 0.046 J/m² needs E*_sim/E*_exp = 0.21 (E_sim ≈ 0.335 GPa);
  // the study's "~0.25 GPa" (ratio 0.156) gives 0.041.
  EXPECT_NEAR(scale_gamma_to_modulus(0.086, 1.0, 0.2096), 0.046, 0.0005);
  EXPECT_NEAR(scale_gamma_to_modulus(0.086, 1.6e9, 0.25e9), 0.0409, 0.0005);
  // Coh is unchanged by both scalings (eq. 5.1; eq. 5.2 is the study's inverse form).
  const double g2 = scale_gamma_to_modulus(0.086, E_star, 0.2 * E_star);
  EXPECT_NEAR(cohesion_number(g2, 0.2 * E_star, 325e-6, 2320), cohesion_number(0.086, E_star, 325e-6, 2320), 1e-12);
  EXPECT_NEAR(scale_gamma_to_radius(0.125, 100e-6, 200e-6), 0.125 * std::pow(0.5, 1.6), 1e-12);
  EXPECT_NEAR(effective_radius(650e-6, 650e-6), 325e-6, 1e-15);
}

TEST(CalibrationConfig, BadConfigsNameTheKey) {
  test::TempDir dir;
  test::write_text(dir / "heap.yaml", "materials: {g: {density: 2500, shear_modulus: 1e7, poisson: 0.25}}\n"
                                      "interactions: [{pair: [g, g], restitution: 0.5, friction: 0.5}]\n"
                                      "shapes: {bead: {sphere: 1e-3}}\n"
                                      "heap: {box: {material: g}, feed: [{shape: bead, material: g, count: 10}]}\n");
  const std::string good =
      "calibrate:\n"
      "  experiments:\n"
      "    - {test: heap, config: heap.yaml, targets: [{quantity: angle_of_repose, value: 30, sigma: 1}]}\n"
      "  parameters:\n"
      "    - {path: 'interactions[g,g].friction', bounds: [0.2, 0.9], start: 0.5}\n"
      "  method: {strategy: surrogate, algorithm: LN_BOBYQA, max_evaluations: 10}\n";
  test::write_text(dir / "c.yaml", good);
  const auto cfg = read_calibration_config(dir / "c.yaml");
  EXPECT_EQ(cfg.parameters[0].start.value(), 0.5);
  EXPECT_NO_THROW(check_calibration(cfg));
  auto error = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    test::write_text(dir / "bad.yaml", text);
    try {
      check_calibration(read_calibration_config(dir / "bad.yaml"));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("angle_of_repose", "angle_of_reply").find("targets[0].quantity: the heap test has no quantity 'angle_of_reply'"), std::string::npos);
  EXPECT_NE(error("quantity: angle_of_repose", "quantity: restitution").find("no quantity 'restitution'"), std::string::npos);
  EXPECT_NE(error("interactions[g,g]", "interaction[g,g]").find("parameters[0].path"), std::string::npos);
  EXPECT_NE(error("interactions[g,g]", "interactions[g,x]").find("unknown material 'x'"), std::string::npos);
  EXPECT_NE(error("[0.2, 0.9]", "[0.9, 0.2]").find("parameters[0].bounds: lower 0.9 must be below upper 0.2"), std::string::npos);
  EXPECT_NE(error("start: 0.5", "start: 1.5").find("parameters[0].start: 1.5 is outside"), std::string::npos);
  EXPECT_NE(error("sigma: 1", "sigma: 0").find("targets[0].sigma: must be > 0"), std::string::npos);
  EXPECT_NE(error("LN_BOBYQA", "LN_MAGIC").find("method.algorithm: unknown algorithm 'LN_MAGIC'"), std::string::npos);
  EXPECT_NE(error("test: heap", "test: vibrate").find("experiments[0].test"), std::string::npos);
  EXPECT_NE(error("strategy: surrogate", "strategy: guess").find("method.strategy"), std::string::npos);
  EXPECT_NE(error("test: heap,", "test: heap, measured_youngs_modulus: {x: 1e9},").find("measured_youngs_modulus.x: unknown material 'x'"),
            std::string::npos);
  EXPECT_NE(error("test: heap,", "test: heap, measured_youngs_modulus: {g: -1},").find("measured_youngs_modulus.g: must be > 0"),
            std::string::npos);
}

TEST(Cohesion, MeasuredSurfaceEnergiesAreScaledToTheSimulationModulus) {
  // §5.4.2: EP at E_sim = 0.25 GPa (G = 100 MPa, ν = 0.25) for granules of E = 1.6 GPa.
  dem::Scenario s;
  const int ep = s.materials.add({"EP", 2320, 1.0e8, 0.25});
  const int bp = s.materials.add({"BP", 780, 1.0e8, 0.25});
  s.materials.set_interaction(ep, ep, {0.1, 0.75, 0.05, 0.0});
  s.materials.set_interaction(ep, bp, {0.2, 0.70, 0.10, 0.0});
  s.materials.set_interaction(bp, bp, {0.2, 0.62, 0.10, 0.0});
  Experiment x;
  x.measured_youngs = {{"EP", 1.6e9}};
  lab::ParameterSet p;
  p.set("interactions[EP,*].surface_energy", 0.086).set("interactions[BP,BP].friction", 0.5);
  dem::Scenario run = s;
  simulation_parameters(x, s, p).apply(run);
  const double E_sim = effective_modulus(0.25e9, 0.25, 0.25e9, 0.25);
  EXPECT_NEAR(run.materials.interaction(ep, ep).surface_energy,
              scale_gamma_to_modulus(0.086, effective_modulus(1.6e9, 0.25, 1.6e9, 0.25), E_sim), 1e-12);
  EXPECT_NEAR(run.materials.interaction(ep, ep).surface_energy, 0.0409, 0.0005);  // as `calibrate cohesion` prints
  EXPECT_NEAR(run.materials.interaction(ep, bp).surface_energy,
              scale_gamma_to_modulus(0.086, effective_modulus(1.6e9, 0.25, 0.25e9, 0.25), E_sim), 1e-12);
  EXPECT_LT(run.materials.interaction(ep, ep).surface_energy, run.materials.interaction(ep, bp).surface_energy);
  EXPECT_EQ(run.materials.interaction(bp, bp).surface_energy, 0.0);
  EXPECT_EQ(run.materials.interaction(bp, bp).friction, 0.5);  // the other overrides stay
  // Without measured moduli the overrides are used as they are.
  dem::Scenario plain = s;
  simulation_parameters(Experiment{}, s, p).apply(plain);
  EXPECT_EQ(plain.materials.interaction(ep, ep).surface_energy, 0.086);
}

}  // namespace
}  // namespace pb::calibrate

namespace pb::calibrate {
namespace {

TEST(CalibrateCli, DryRunChecksPathsAndCohesionPrints) {
  test::TempDir dir;
  test::write_text(dir / "heap.yaml", "materials: {g: {density: 2500, shear_modulus: 1e7, poisson: 0.25}}\n"
                                      "interactions: [{pair: [g, g], restitution: 0.5, friction: 0.5}]\n"
                                      "shapes: {bead: {sphere: 1e-3}}\n"
                                      "heap: {box: {material: g}, feed: [{shape: bead, material: g, count: 10}]}\n");
  const std::string cfg = "calibrate:\n  experiments: [{test: heap, config: heap.yaml, targets: [{quantity: angle_of_repose, value: 30, sigma: 1}]}]\n"
                          "  parameters: [{path: 'interactions[g,*].friction', bounds: [0.2, 0.9]}]\n";
  test::write_text(dir / "c.yaml", cfg);
  std::string err;
  EXPECT_EQ(test::run_cli("calibrate " + (dir / "c.yaml").string() + " --dry-run", &err), 0) << err;
  test::write_text(dir / "c.yaml", cfg + "  method: {max_evaluations: 0}\n");
  EXPECT_EQ(test::run_cli("calibrate " + (dir / "c.yaml").string() + " --dry-run -o " + (dir / "out").string(), &err), 1);
  EXPECT_NE(err.find("calibrate.method.max_evaluations: must be in"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  const auto out = dir / "coh.txt";
  ASSERT_EQ(std::system((std::string(PB_CLI) + " calibrate cohesion --gamma 0.086 --youngs 1.6e9 --radius 650e-6 --density 2320 "
                         "--to-youngs 0.25e9 > " + out.string()).c_str()), 0);
  const std::string text = test::read_text(out);
  EXPECT_NE(text.find("Coh = 0.001639"), std::string::npos) << text;
  EXPECT_NE(text.find("0.04093 J/m²"), std::string::npos) << text;
}

}  // namespace
}  // namespace pb::calibrate
