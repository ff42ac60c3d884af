#pragma once
/// Calibration of DEM parameters against lab measurements (`powderbench calibrate`): the
/// config, the evaluations and their history, and the two strategies: `direct` (an NLopt
/// algorithm on the misfit) and `surrogate` (a Latin-hypercube design, one Gaussian process
/// per measured quantity, NLopt on the surrogate proposes, the DEM verifies).
#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pb/calibrate/gaussian_process.hpp"
#include "pb/dem/scenario.hpp"
#include "pb/lab/parameter_set.hpp"

namespace pb::calibrate {

struct Target {
  std::string quantity;        ///< e.g. angle_of_repose (see quantity_names())
  double value = 0, sigma = 0; ///< the measurement and its uncertainty, in the quantity's unit
};

struct Experiment {
  std::string test;                  ///< heap, pack, drop, discharge
  std::filesystem::path config;      ///< the lab config
  std::vector<Target> targets;
  /// `measured_youngs_modulus: {M: E}` [Pa]: the experiment's surface energies (its config's
  /// and the calibrated ones) are the measured Γ at these real moduli, and each run uses
  /// Γ_sim = Γ_exp (E*_sim/E*_exp)^{2/5} (eq. 5.1) per pair; unlisted materials keep theirs.
  std::map<std::string, double> measured_youngs;
};

struct ParameterSpec {
  std::string path;                  ///< a ParameterSet key path
  double lower = 0, upper = 1;
  std::optional<double> start;
};

struct Method {
  std::string strategy = "surrogate";  ///< surrogate | direct
  std::string algorithm = "LN_BOBYQA"; ///< NLopt: the direct optimiser, or the surrogate's
  std::string local_algorithm = "LN_BOBYQA";  ///< for G_MLSL_LDS
  int initial_design = 0;              ///< surrogate: LHS points (0: 2 d + 2)
  int max_evaluations = 24;
  double exploration = 1.0;            ///< surrogate: κ of the optimistic misfit
};

struct CalibrationConfig {
  std::filesystem::path file;
  std::vector<Experiment> experiments;
  std::vector<ParameterSpec> parameters;
  Method method;
  int replicates = 1;
  double within_sigma = 1.0;           ///< stop: every target within this many σ at a verified point
  unsigned long seed = 1;
};

/// Reads and checks a calibration config: unknown keys, quantities or algorithms, reversed
/// bounds, a start outside them, σ <= 0 and a test without the quantity are one-line errors
/// naming the file and key.
CalibrationConfig read_calibration_config(const std::filesystem::path& path);

/// Quantities by test and where they are in the test's report: {name, JSON pointer, unit}.
struct QuantityInfo {
  std::string name, pointer, unit;
};
const std::vector<QuantityInfo>& quantities_of(const std::string& test);
/// Quantity `name` of `test`, or nullptr.
const QuantityInfo* quantity_info(const std::string& test, const std::string& name);

/// One evaluated parameter point.
struct Evaluation {
  int index = 0;
  std::vector<double> x;                 ///< parameter values (as in the config, not scaled)
  std::vector<unsigned long> seeds;      ///< one per replicate
  std::vector<std::vector<double>> values;  ///< [target][replicate]
  std::vector<double> mean, spread;      ///< per target: replicate mean and standard deviation
  double objective = 0;                  ///< Σ ((mean − value)/σ)²
  bool ok = true;
  std::string reason;                    ///< why a failed point failed
  double wall_seconds = 0;
  std::string run_folder;
};
nlohmann::json to_json(const Evaluation& e, const CalibrationConfig& c);
Evaluation evaluation_from_json(const nlohmann::json& j, const CalibrationConfig& c);

/// What a point's runs measured: [target][replicate], or a failure reason. An evaluator may
/// run the DEM (lab_evaluator) or anything else (tests use analytic functions).
struct Measurement {
  std::vector<std::vector<double>> values;
  std::string failure;  ///< non-empty: the point failed (blew up, jammed, formed no heap, …)
};
using Evaluator = std::function<Measurement(const std::vector<double>& x, int index, const std::vector<unsigned long>& seeds)>;

/// The DEM evaluator: each experiment's lab test in-process with the parameters applied,
/// run folders (and checkpoints) under `runs_dir` if given, `threads` per run.
Evaluator lab_evaluator(const CalibrationConfig& c, std::optional<std::filesystem::path> runs_dir, int threads);

/// The overrides a run of experiment `x` uses: `p`, with every surface energy of the
/// resulting scenario scaled from the measured moduli to the simulation's (eq. 5.1) when
/// the experiment gives `measured_youngs_modulus`; `p` unchanged otherwise.
lab::ParameterSet simulation_parameters(const Experiment& x, const dem::Scenario& s, const lab::ParameterSet& p);
/// Throws pb::Error naming `measured_youngs_modulus.M` for a material `s` does not have.
void check_measured_moduli(const Experiment& x, const dem::Scenario& s);

/// Checks every experiment's config against the parameter paths (at the start or the
/// middle of the bounds) without running.
void check_calibration(const CalibrationConfig& c);

struct CalibrationOptions {
  std::optional<std::filesystem::path> out_dir;  ///< history.jsonl, calibration.json
  bool resume = false;                           ///< reuse the evaluations in out_dir's history
  int jobs = 1;                                  ///< points evaluated at once (initial design)
  bool progress = true;
};

struct ParameterRange {
  /// The span of the region where the surrogate predicts every target within the stop band
  double lower = 0, upper = 0;
};

struct CalibrationResult {
  std::vector<Evaluation> history;
  int best = -1;                       ///< index into history of the best verified point
  bool converged = false;              ///< the best point meets `stop`
  std::vector<Prediction> prediction;  ///< surrogate at the best point, per target (surrogate strategy)
  std::vector<ParameterRange> range;   ///< per parameter
  Eigen::MatrixXd sensitivity;         ///< d target / d parameter at the best point (surrogate)
  std::vector<std::string> warnings;
};

/// Runs the calibration with `evaluate`; writes the history line by line and
/// calibration.json when an output folder is given.
CalibrationResult calibrate(const CalibrationConfig& c, const Evaluator& evaluate, const CalibrationOptions& o = {});
nlohmann::json to_json(const CalibrationResult& r, const CalibrationConfig& c);

/// Seeds of evaluation `index`: from the config's seed and the index only, so a resumed or
/// parallel calibration runs each point with the same seeds.
std::vector<unsigned long> evaluation_seeds(const CalibrationConfig& c, int index);

}  // namespace pb::calibrate
