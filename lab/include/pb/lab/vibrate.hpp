#pragma once
/// vibrate — continue from a heap state with sinusoidal vibration of the whole box (default
/// 6 mm, 8 Hz, vertical); snapshots at given times.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "pb/core/config_node.hpp"
#include "pb/imaging/segregation.hpp"
#include "pb/lab/lab_geometry.hpp"
#include "pb/lab/lab_types.hpp"
#include "pb/lab/run_control.hpp"

namespace pb::lab {

struct VibrateSetup {
  std::vector<dem::Particle> from;   ///< the starting state (read from `from:`, a particles CSV)
  std::filesystem::path from_file;
  BoxSpec box;
  int box_material = 0;
  dem::Motion motion;                ///< of every wall
  double duration = 2, check_every = 1e-3;
  double scale = 1;
  std::vector<double> snapshots;     ///< times [s], sorted, in (0, duration]
  /// The `segregation:` section: analysed at t = 0 and at every snapshot.
  std::optional<imaging::SegregationOptions> segregation;
};

struct VibrateSnapshot {
  double time = 0;
  std::vector<dem::Particle> particles;
};

struct VibrateResult {
  std::vector<VibrateSnapshot> snapshots;
  dem::Motion motion;
  std::filesystem::path from_file;
  long lost = 0;
  RunSummary run;
  /// With a segregation section: {time: [...], states: [report per time]} (t = 0 first).
  nlohmann::json segregation;
};

VibrateSetup read_vibrate_setup(const ConfigNode& section, const dem::Scenario& s);
VibrateResult run_vibrate(const dem::Scenario& s, const VibrateSetup& setup, const RunControl& rc = {});
nlohmann::json to_json(const VibrateResult& r);

}  // namespace pb::lab
