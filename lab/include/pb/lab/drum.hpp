#pragma once
/// drum — a horizontal cylinder (axis ŷ through the origin, 0 ≤ y ≤ length, end walls at
/// both ends) filled while still, then turned at `rpm` (a GranuDrum-style test): the dynamic
/// angle of repose of the free surface in steady rotation, and the radial and axial
/// segregation of each material over time.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pb/core/config_node.hpp"
#include "pb/core/sphere.hpp"
#include "pb/lab/lab_types.hpp"
#include "pb/lab/run_control.hpp"

namespace pb::lab {

/// How the free surface is found: cells of side `cell` in the x–z cross-section (through
/// the whole length), a column's surface where its solid fraction falls below `threshold`
/// × the bed's (the 90th percentile of the cells'), a line fitted through the columns with
/// |x| ≤ central_fraction × R (the GranuDrum's central part, away from the wall).
struct DrumSurfaceSpec {
  double cell = 0;              ///< [m]; 0: twice the largest element diameter (run_drum: of the shapes; measure_drum_surface: of the spheres given)
  double threshold = 0.5;
  double central_fraction = 0.6;
};

struct DrumSetup {
  double diameter = 0.084, length = 0.02;
  int material = 0, end_material = 0;
  bool end_walls_turn = true;   ///< the end walls turn with the drum (false: held still)
  Feed feed;
  double fill = 0;              ///< fraction of the drum's volume (0: the feed's own amounts)
  double fill_solid_fraction = 0.6;  ///< the bed's assumed solid fraction, to turn `fill` into a mass
  double rpm = 10;
  double revolutions = 3, warmup_revolutions = 1;
  int samples_per_revolution = 24;
  SettleSpec settle;            ///< before turning: fed and settled ...
  double fill_time_limit = 2;   ///< ... or this simulated time [s], whichever comes first
  double scale = 1, check_every = 1e-3;
  int axial_bins = 8;
  DrumSurfaceSpec surface;
};

/// The free surface of a drum's bed (from element spheres and their volumes).
struct DrumSurface {
  bool valid = false;
  double angle_deg = 0;         ///< atan |slope| of the fitted line
  double slope = 0, intercept = 0, r2 = 0;  ///< z = intercept + slope x [m]
  std::vector<double> x, z;     ///< the column surface points used [m]
};
DrumSurface measure_drum_surface(const std::vector<Sphere>& spheres, const std::vector<double>& volume, double radius,
                                 double length, const DrumSurfaceSpec& spec);

/// Segregation of one material at one time: the axial CoV of its mass fraction over
/// `axial_bins` slices along the drum, and its radial index: the mass-weighted mean distance
/// of its elements (in x–z) from the middle of the free surface's chord over that of all
/// the bed (< 1: towards the core of the circulation; 1: mixed).
struct DrumMixing {
  double axial_cov = 0, radial_index = 1, mass_fraction = 0;
};

struct DrumSample {
  double time = 0;              ///< since the rotation started [s]
  DrumSurface surface;
  std::map<std::string, DrumMixing> materials;
};

struct DrumResult {
  unsigned long seed = 0;
  double diameter = 0, length = 0, rpm = 0, period = 0, rotation_start = 0, mass = 0, scale = 1;
  double fill_fraction = 0;     ///< solid volume / drum volume, as inserted
  bool settled_before_turning = false;
  std::vector<DrumSample> samples;
  double dynamic_angle_deg = 0, dynamic_angle_sd = 0;  ///< over the samples after the warm-up
  int steady_samples = 0;
  long lost = 0;
  RunSummary run;
};

DrumSetup read_drum_setup(const ConfigNode& section, const dem::Scenario& s);
DrumResult run_drum(const dem::Scenario& s, const DrumSetup& setup, const RunControl& rc = {});
nlohmann::json to_json(const DrumResult& r);

}  // namespace pb::lab
