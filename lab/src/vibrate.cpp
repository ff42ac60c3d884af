// vibrate: continue from a heap state with sinusoidal vibration of the whole box.
#include "pb/lab/vibrate.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "lab_common.hpp"
#include "lab_plots.hpp"
#include "segregation_setup.hpp"
#include "pb/core/log.hpp"
#include "pb/dem/scenario_reader.hpp"
#include "pb/dem/state_tables.hpp"

namespace pb::lab {

VibrateSetup read_vibrate_setup(const ConfigNode& c, const Scenario& s) {
  c.allow({"from", "box", "amplitude", "frequency", "axis", "duration", "snapshots", "scale", "check_every", "segregation"});
  VibrateSetup v;
  const ConfigNode bc = c.sub("box");
  v.box = read_box(bc);
  v.box_material = dem::material_ref(bc, "material", s);
  v.scale = c.positive("scale", 1.0);
  v.from_file = c.file_path("from");
  v.from = dem::read_particles_csv(v.from_file, s);
  v.motion.kind = dem::Motion::Kind::vibrate;
  v.motion.amplitude = c.positive("amplitude", 0.006);
  v.motion.frequency = c.positive("frequency", 8.0);
  v.motion.axis = c.vec3("axis", Eigen::Vector3d::UnitZ());
  if (!(v.motion.axis.norm() > 0)) c.fail("axis", "must be non-zero");
  v.duration = c.positive("duration", v.duration);
  v.check_every = c.positive("check_every", v.check_every);
  v.snapshots = c.numbers("snapshots");
  if (v.snapshots.empty())
    for (int k = 1; k <= 4; ++k) v.snapshots.push_back(v.duration * k / 4);
  std::sort(v.snapshots.begin(), v.snapshots.end());
  if (c.has("segregation")) v.segregation = read_segregation(c.sub("segregation"), s);
  for (double t : v.snapshots)
    if (!(t > 0 && t <= v.duration)) c.fail("snapshots", fmt::format("time {} is not in (0, duration]", t));
  return v;
}

VibrateResult run_vibrate(const Scenario& scenario, const VibrateSetup& v, const RunControl& rc) {
  const ThreadScope threads(rc.threads);
  Scenario sc = scenario;
  scale_shapes(sc, v.scale);
  sc.particles = v.from;
  sc.factories.clear();
  add_box_walls(sc, v.box, v.box_material);
  for (auto& w : sc.walls) w.motion = v.motion;
  sc.domain = Eigen::AlignedBox3d(Eigen::Vector3d(-0.05, -0.05, -v.motion.amplitude - 0.05),
                                  Eigen::Vector3d(v.box.width + 0.05, v.box.depth + 0.05, v.box.height + 0.2));
  sc.duration = v.duration;
  sc.check();
  Simulation sim(std::move(sc));
  VibrateResult r;
  r.motion = v.motion;
  r.from_file = v.from_file;
  std::size_t next = 0;
  if (v.segregation) r.segregation = {{"time", nlohmann::json::array()}, {"states", nlohmann::json::array()}};
  auto analyse = [&] {  // the box where the vibration has it now, up to the bed's top
    if (!v.segregation) return;
    const Eigen::Vector3d shift = v.motion.displacement(sim.time());
    const double top = highest_element_top(sim) - shift.z();
    const Eigen::AlignedBox3d region(shift, shift + Eigen::Vector3d(v.box.width, v.box.depth, std::min(top, v.box.height)));
    std::optional<std::filesystem::path> dir;
    if (rc.out_dir) dir = *rc.out_dir / "segregation" / fmt::format("t{:.3f}", sim.time());
    r.segregation["time"].push_back(sim.time());
    r.segregation["states"].push_back(analyse_state(sim, *v.segregation, region, dir));
  };
  analyse();
  auto snapshot = [&] {
    r.snapshots.push_back({sim.time(), particles_of(sim)});
    if (rc.out_dir) write_final_state(*rc.out_dir, sim, fmt::format("t{:.3f}", sim.time()));
    analyse();
    ++next;
  };
  run_checked(sim, v.check_every, v.duration, rc, "vibrate", [&] {
    while (next < v.snapshots.size() && sim.time() >= v.snapshots[next] - 0.5 * sim.dt()) snapshot();
    return false;
  });
  while (next < v.snapshots.size()) snapshot();
  r.lost = sim.stats().lost;
  r.run = run_summary(sim);
  if (rc.out_dir) write_final_state(*rc.out_dir, sim);
  if (rc.out_dir && v.segregation) plot_segregation_vs_time(*rc.out_dir / "segregation", r.segregation);
  log::info("vibrate: {:.2f} s at {} mm / {} Hz, {} snapshots, {} particles lost", v.duration, v.motion.amplitude * 1e3,
            v.motion.frequency, r.snapshots.size(), r.lost);
  return r;
}

nlohmann::json to_json(const VibrateResult& r) {
  nlohmann::json shots = nlohmann::json::array();
  for (const auto& s : r.snapshots) {
    const std::string stem = fmt::format("t{:.3f}", s.time);
    shots.push_back({{"time", s.time}, {"spheres", "spheres_" + stem + ".csv"}, {"particles", "particles_" + stem + ".csv"}});
  }
  nlohmann::json j = {{"test", "vibrate"},
          {"from", r.from_file.string()},
          {"amplitude", r.motion.amplitude},
          {"frequency", r.motion.frequency},
          {"axis", {r.motion.axis.x(), r.motion.axis.y(), r.motion.axis.z()}},
          {"snapshots", shots},
          {"lost", r.lost},
          {"run", to_json(r.run)},
          {"units", {{"lengths", "m"}, {"frequency", "Hz"}, {"time", "s"}}}};
  if (!r.segregation.is_null()) j["segregation"] = r.segregation;
  return j;
}

}  // namespace pb::lab
