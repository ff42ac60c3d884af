#pragma once
/// heap — pour through the funnel into the thin Perspex box (thesis §4.1); the angle of
/// repose by the study's method and by a line fit per side, height, mass per material, bulk
/// density, funnel discharge times, outlet mass fractions per material vs time.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pb/core/config_node.hpp"
#include "pb/imaging/segregation.hpp"
#include "pb/lab/heap_profile.hpp"
#include "pb/lab/lab_geometry.hpp"
#include "pb/lab/lab_types.hpp"
#include "pb/lab/run_control.hpp"

namespace pb::lab {

struct HeapSetup {
  BoxSpec box;
  int box_material = 0;
  bool funnel_on = true;                ///< false: feed straight from feed_region
  FunnelSpec funnel;
  int funnel_material = 0;
  Feed feed;
  double feed_height = 0;               ///< of the feed region in the cone (0: 0.3 cone heights)
  std::optional<Eigen::AlignedBox3d> feed_region;  ///< instead of the funnel's cone
  double scale = 1;                     ///< every shape's size ×
  SettleSpec settle;
  double max_time = 10, check_every = 1e-3, outlet_bin = 0.1;
  double column_width = 0;              ///< profile columns (0: two largest element diameters)
  /// The `segregation:` section: front view, layers and whole heap of the final state.
  std::optional<imaging::SegregationOptions> segregation;
};

/// Mass fraction of each material in the stream leaving the funnel, per time bin.
struct OutletSeries {
  double bin_seconds = 0.1;
  std::vector<double> time, mass;                       ///< bin centres [s], mass per bin [kg]
  std::map<std::string, std::vector<double>> fraction;  ///< by material name
};

struct HeapResult {
  bool settled = false;
  unsigned long seed = 0;
  double scale = 1, column_width = 0;
  ReposeAngle angle;                    ///< both sides, study method and line fit
  HeapProfile profile;
  double heap_mass = 0, heap_volume = 0, bulk_density = 0;  ///< [kg], [m³], [kg/m³]
  std::map<std::string, double> mass_by_material;           ///< [kg]
  std::optional<double> first_out, funnel_empty, discharge_time;  ///< [s]
  OutletSeries outlet;
  BoxSpec box;
  FunnelSpec funnel;
  RunSummary run;
  nlohmann::json segregation;           ///< analyse_segregation's report (null without the section)
};

/// The `heap:` section; material and shape names resolved in `s`.
HeapSetup read_heap_setup(const ConfigNode& section, const dem::Scenario& s);
HeapResult run_heap(const dem::Scenario& s, const HeapSetup& setup, const RunControl& rc = {});

/// The scenario run_heap runs: the config's, scaled, with the box, the funnel and the feed,
/// for max_time (e.g. to export it to another code).
dem::Scenario heap_scenario(dem::Scenario s, const HeapSetup& setup);
nlohmann::json to_json(const HeapResult& r);

}  // namespace pb::lab
