#pragma once
/// drop — one particle dropped on a plate; the measured restitution (rebound / impact speed
/// of the centre of mass), rebound height and contact time.
#include <optional>

#include "pb/core/config_node.hpp"
#include "pb/lab/lab_types.hpp"
#include "pb/lab/run_control.hpp"

namespace pb::lab {

struct DropSetup {
  int shape = 0, material = 0, plate_material = 0;
  double height = 0.2;                         ///< drop height of the lowest point [m]
  std::optional<double> impact_velocity;       ///< instead: start just clear of the plate at this speed
  std::optional<Eigen::Quaterniond> orientation;  ///< none: random from the seed
  double scale = 1;
  double max_time = 0;                         ///< 0: three free-fall times + 0.05 s
};

struct DropResult {
  double drop_height = 0, impact_velocity = 0, rebound_velocity = 0, restitution = 0;
  double rebound_height = 0, restitution_from_height = 0;
  std::optional<double> contact_time;
  bool completed = false;
  RunSummary run;
};

DropSetup read_drop_setup(const ConfigNode& section, const dem::Scenario& s);
DropResult run_drop(const dem::Scenario& s, const DropSetup& setup, const RunControl& rc = {});
nlohmann::json to_json(const DropResult& r);

}  // namespace pb::lab
