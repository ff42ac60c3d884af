#pragma once
/// Virtual lab tests (`powderbench heap|pack|drop|discharge|vibrate CONFIG.yaml`): each
/// builds a DEM scenario from a short config (a scenario file, usually `include:`-ing the
/// study's materials from data/, plus a section named after the test), runs it until its
/// own stop criterion, measures like the laboratory procedure and writes JSON + the final
/// DEM state. Config keys: docs/validation.md.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace pb::dem::lab {

struct LabOptions {
  std::filesystem::path out_dir;
  bool progress = true;
  int replicates = 1;     ///< K runs with seeds seed, seed+1, …; mean ± std of every number
  long seed_offset = 0;   ///< added to the config's seed (set per replicate)
  /// heap and pack: continue from <out>/checkpoint.bin (written every `checkpoint_every`
  /// seconds of simulated time and at the end), bit for bit.
  bool resume = false;
  double checkpoint_every = 0.05;
  /// Sensitivity overrides, applied after the config is read: rolling friction of every
  /// pair, the size scale, a shape's clump file.
  std::optional<double> rolling_friction, scale;
  std::vector<std::pair<std::string, std::filesystem::path>> shape_files;
};

/// "rolling_friction=0.01,0.05,0.1", "scale=1,1.26,1.587,2" or "shape:TAED=a.json,b.json":
/// one run (with its replicates) per value in <out>/sweep_K, and <out>/<kind>_sweep.json.
nlohmann::json run_lab_sweep(const std::string& kind, const std::filesystem::path& config, const LabOptions& options,
                             const std::string& sweep);

/// The test names: heap, pack, drop, discharge, vibrate.
const std::vector<std::string>& lab_test_names();

/// Runs test `kind` on `config`; writes <out>/<kind>.json (and, with replicates,
/// <out>/rep_K/ per run plus <out>/<kind>_replicates.json). Returns the written report.
nlohmann::json run_lab_test(const std::string& kind, const std::filesystem::path& config, const LabOptions& options);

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

}  // namespace pb::dem::lab
