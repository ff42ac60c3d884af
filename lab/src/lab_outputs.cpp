// What the lab tests write and report: the final DEM state, the report JSON, the run summary.
#include <omp.h>

#include <cmath>

#include "lab_common.hpp"
#include "pb/dem/run.hpp"
#include "pb/dem/wall_geometry.hpp"

namespace pb::lab {

void write_final_state(const std::filesystem::path& dir, const Simulation& sim, const std::string& stem) {
  dem::write_particles_csv(dir / ("particles_" + stem + ".csv"), sim);
  dem::write_spheres_csv(dir / ("spheres_" + stem + ".csv"), sim);
  dem::write_spheres_vtp(dir / ("spheres_" + stem + ".vtp"), sim);
  if (!sim.scenario().walls.empty()) dem::write_walls_vtp(dir / ("walls_" + stem + ".vtp"), sim);
}

RunSummary run_summary(const Simulation& sim) {
  const auto& st = sim.stats();
  RunSummary r;
  r.time = sim.time();
  r.steps = st.steps;
  r.dt = sim.dt();
  r.wall_seconds = st.wall_seconds;
  r.sphere_steps_per_s = st.sphere_steps_per_s();
  r.neighbour_builds = st.neighbour_builds;
  r.particles = sim.bodies().size();
  r.spheres = sim.elements().size();
  r.inserted = st.inserted;
  r.lost = st.lost;
  r.threads = omp_get_max_threads();
  return r;
}

nlohmann::json to_json(const RunSummary& r) {
  return {{"time", r.time},
          {"steps", r.steps},
          {"dt", r.dt},
          {"wall_seconds", r.wall_seconds},
          {"sphere_steps_per_s", r.sphere_steps_per_s},
          {"neighbour_builds", r.neighbour_builds},
          {"particles", r.particles},
          {"spheres", r.spheres},
          {"inserted", r.inserted},
          {"lost", r.lost},
          {"threads", r.threads}};
}

nlohmann::json slope_json(const SlopeMeasurement& s) {
  if (!s.valid) return nullptr;
  return {{"angle_deg", s.angle_deg}, {"fit_angle_deg", s.fit_angle_deg},
          {"r2", std::isfinite(s.r2) ? nlohmann::json(s.r2) : nlohmann::json(nullptr)},
          {"x10", s.x10}, {"x90", s.x90}, {"z_low", s.z_low}, {"z_top", s.z_top}, {"points", s.points}};
}

nlohmann::json funnel_json(const FunnelSpec& f) {
  return {{"top_diameter", f.top_diameter}, {"outlet_diameter", f.outlet_diameter}, {"half_angle_deg", f.half_angle_deg},
          {"stem_length", f.stem_length}, {"outlet_height", f.outlet_height}};
}

nlohmann::json optional_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

}  // namespace pb::lab
