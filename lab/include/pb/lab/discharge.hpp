#pragma once
/// discharge — fill the funnel behind a gate, let it settle, slide the gate away and time
/// the emptying: discharge time and mass flow rate.
#include <array>

#include "pb/core/config_node.hpp"
#include "pb/lab/lab_geometry.hpp"
#include "pb/lab/lab_types.hpp"
#include "pb/lab/run_control.hpp"

namespace pb::lab {

struct DischargeSetup {
  FunnelSpec funnel;
  int material = 0;
  Feed fill;
  double feed_height = 0;  ///< 0: 0.3 cone heights
  double scale = 1;
  SettleSpec settle;
  double max_time = 10, fill_time = 5, check_every = 1e-3;
};

struct DischargeResult {
  unsigned long seed = 0;
  double fill_mass = 0, discharged_mass = 0;
  bool fill_settled = false, emptied = false, jammed = false;
  double first_out = -1, last_out = 0, discharge_time = 0;
  double mass_flow_rate = 0;       ///< steady: line fit of m(t) between 20 % and 80 % [kg/s]
  double rate_intercept = 0;       ///< of that line, m = a + rate t [kg]
  std::array<double, 2> rate_window{0, 0};  ///< its first and last time [s]
  double mean_mass_flow_rate = 0;  ///< discharged mass over the discharge time [kg/s]
  std::vector<double> curve_time, curve_mass;  ///< discharged mass vs time
  FunnelSpec funnel;
  RunSummary run;
};

DischargeSetup read_discharge_setup(const ConfigNode& section, const dem::Scenario& s);
DischargeResult run_discharge(const dem::Scenario& s, const DischargeSetup& setup, const RunControl& rc = {});
nlohmann::json to_json(const DischargeResult& r);

}  // namespace pb::lab
