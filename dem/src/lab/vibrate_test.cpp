// powderbench vibrate — continue from a heap state with sinusoidal vibration of the whole
// box (default 6 mm, 8 Hz, vertical); snapshots at given times for CoV vs time.
#include <fmt/format.h>

#include <cmath>

#include "lab_common.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"

namespace pb::dem::lab {

nlohmann::json run_vibrate(const std::filesystem::path& config, const LabOptions& o) {
  auto [sc, c] = load_lab_config(config, "vibrate", o);
  c.allow({"from", "box", "amplitude", "frequency", "axis", "duration", "snapshots", "scale", "check_every"});
  const Cfg bc = c.sub("box");
  const BoxSpec box = read_box(bc);
  const int mat = material_index(sc, bc.text("material"), bc, "material");
  scale_shapes(sc, c.positive("scale", 1.0));
  std::filesystem::path from(c.text("from"));
  if (from.is_relative()) from = config.parent_path() / from;
  sc.particles = read_particles_csv(from, sc);
  sc.factories.clear();
  add_box_walls(sc, box, mat);
  Motion m;
  m.kind = Motion::Kind::vibrate;
  m.amplitude = c.positive("amplitude", 0.006);
  m.frequency = c.positive("frequency", 8.0);
  m.axis = c.vec3("axis", Eigen::Vector3d::UnitZ());
  if (!(m.axis.norm() > 0)) c.fail("axis", "must be non-zero");
  for (auto& w : sc.walls) w.motion = m;
  const double duration = c.positive("duration", 2.0);
  std::vector<double> snaps = c.numbers("snapshots");
  if (snaps.empty())
    for (int k = 1; k <= 4; ++k) snaps.push_back(duration * k / 4);
  std::sort(snaps.begin(), snaps.end());
  for (double t : snaps)
    if (!(t > 0 && t <= duration)) c.fail("snapshots", fmt::format("time {} is not in (0, duration]", t));
  sc.domain = Eigen::AlignedBox3d(Eigen::Vector3d(-0.05, -0.05, -m.amplitude - 0.05),
                                  Eigen::Vector3d(box.width + 0.05, box.depth + 0.05, box.height + 0.2));
  sc.duration = duration;
  sc.check();
  Simulation sim(std::move(sc));
  nlohmann::json shots = nlohmann::json::array();
  std::size_t next = 0;
  auto snapshot = [&] {
    const std::string stem = fmt::format("t{:.3f}", sim.time());
    write_final_state(o.out_dir, sim, stem);
    shots.push_back({{"time", sim.time()}, {"spheres", "spheres_" + stem + ".csv"}, {"particles", "particles_" + stem + ".csv"}});
  };
  run_checked(sim, c.positive("check_every", 1e-3), duration, o.progress, "vibrate", [&] {
    while (next < snaps.size() && sim.time() >= snaps[next] - 0.5 * sim.dt()) snapshot(), ++next;
    return false;
  });
  while (next < snaps.size()) snapshot(), ++next;
  nlohmann::json r = {{"test", "vibrate"},
                      {"config", config.string()},
                      {"from", from.string()},
                      {"amplitude", m.amplitude},
                      {"frequency", m.frequency},
                      {"axis", {m.axis.x(), m.axis.y(), m.axis.z()}},
                      {"snapshots", shots},
                      {"run", run_json(sim)}};
  write_final_state(o.out_dir, sim);
  write_report(o.out_dir, "vibrate", r);
  log::info("vibrate: {:.2f} s at {} mm / {} Hz, {} snapshots, {} particles lost", duration, m.amplitude * 1e3, m.frequency,
            shots.size(), sim.stats().lost);
  return r;
}

}  // namespace pb::dem::lab
