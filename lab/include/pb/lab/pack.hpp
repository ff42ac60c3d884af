#pragma once
/// pack — pour into a cylinder from a set height; bulk density and solid fraction in a core
/// region away from the walls and over the filled volume.
#include "pb/core/config_node.hpp"
#include "pb/lab/lab_types.hpp"
#include "pb/lab/packing.hpp"
#include "pb/lab/run_control.hpp"

namespace pb::lab {

struct PackSetup {
  double diameter = 0.05, height = 0.1;
  int material = 0;
  Feed feed;
  double pour_height = 0;      ///< 0: the cylinder's height
  double feed_thickness = 0;   ///< 0: 0.3 radii
  double scale = 1;
  SettleSpec settle;
  double max_time = 5, check_every = 1e-3;
  double core_margin = 0;      ///< 0: three largest element diameters
};

struct PackResult {
  bool settled = false;
  unsigned long seed = 0;
  double scale = 1, fill_height = 0, diameter = 0, height = 0;
  Region core_region;
  Packing core;                ///< in the core region
  double bulk_density_total = 0, solid_fraction_total = 0, mass = 0;  ///< over the filled volume
  RunSummary run;
};

PackSetup read_pack_setup(const ConfigNode& section, const dem::Scenario& s);
PackResult run_pack(const dem::Scenario& s, const PackSetup& setup, const RunControl& rc = {});
nlohmann::json to_json(const PackResult& r);

}  // namespace pb::lab
