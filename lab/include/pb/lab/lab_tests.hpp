#pragma once
/// The lab tests by name, for the CLI, sweeps and replicates: one run of a loaded config
/// with a ParameterSet, reported as JSON (the typed results are in heap.hpp, pack.hpp, …).
/// Config keys: docs/validation.md; the API: docs/lab.md.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pb/lab/lab_config.hpp"
#include "pb/lab/parameter_set.hpp"
#include "pb/lab/run_control.hpp"

namespace pb::lab {

/// heap, pack, drop, discharge, vibrate, drum.
const std::vector<std::string>& lab_test_names();

/// Applies `params` to a copy of the config and reads the test's set-up from it, without
/// running: every path, pair and value is checked (throws pb::Error naming the first bad one).
void check_parameters(const LabConfig& config, const ParameterSet& params);

/// One run: the test's report (to_json of its result) with "config" and "parameters" added.
/// With an output folder (created if needed) the test writes its files there and run_lab the
/// report, <test>.json.
nlohmann::json run_lab(const LabConfig& config, const ParameterSet& params, const RunControl& rc = {});

/// K runs with seeds seed + k (k = 0 … K−1; rep_k/ folders when writing) and the mean and
/// population standard deviation of every number (<kind>_replicates.json). K = 1: run_lab.
nlohmann::json run_lab_replicates(const LabConfig& config, const ParameterSet& params, int replicates,
                                  const RunControl& rc = {});

/// The grid of `sweeps` (every combination; each point checked before the first run), each
/// point with its replicates (sweep_k/ folders, <kind>_sweep.json and .csv when writing).
nlohmann::json run_lab_sweep(const LabConfig& config, const std::vector<Sweep>& sweeps, const ParameterSet& base,
                             int replicates, const RunControl& rc = {});

/// Mean and population standard deviation of every number (by JSON path) over `runs`.
nlohmann::json summarise_replicates(const std::vector<nlohmann::json>& runs);

/// `powderbench measure heap`: the heap measurements on an existing element-sphere table
/// (ours, or converted from another code's dump): angle of repose both ways, height.
/// Spheres with x outside [0, width] or z above z_max are ignored.
nlohmann::json measure_heap_file(const std::filesystem::path& spheres_csv, double width, double column_width, double z_max);

/// `powderbench measure pack`: solid fraction in the core of a vertical cylinder of radius R
/// on its axis (x0, y0), the core `margin` from the wall, floor and bed surface (sphere
/// volumes, so for non-overlapping spheres only).
nlohmann::json measure_pack_file(const std::filesystem::path& spheres_csv, double radius, double x0, double y0,
                                 double margin);

}  // namespace pb::lab
