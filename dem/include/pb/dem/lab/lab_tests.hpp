#pragma once
/// Virtual lab tests (`powderbench heap|pack|drop|discharge|vibrate CONFIG.yaml`): each
/// builds a DEM scenario from a short config (a scenario file, usually `include:`-ing the
/// study's materials from data/, plus a section named after the test), runs it until its
/// own stop criterion, measures like the laboratory procedure and writes JSON + the final
/// DEM state. Config keys: docs/validation.md.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace pb::dem::lab {

struct LabOptions {
  std::filesystem::path out_dir;
  bool progress = true;
  int replicates = 1;     ///< K runs with seeds seed, seed+1, …; mean ± std of every number
  long seed_offset = 0;   ///< added to the config's seed (set per replicate)
};

/// The test names: heap, pack, drop, discharge, vibrate.
const std::vector<std::string>& lab_test_names();

/// Runs test `kind` on `config`; writes <out>/<kind>.json (and, with replicates,
/// <out>/rep_K/ per run plus <out>/<kind>_replicates.json). Returns the written report.
nlohmann::json run_lab_test(const std::string& kind, const std::filesystem::path& config, const LabOptions& options);

/// Mean and population standard deviation of every number (by JSON path) over `runs`.
nlohmann::json summarise_replicates(const std::vector<nlohmann::json>& runs);

}  // namespace pb::dem::lab
