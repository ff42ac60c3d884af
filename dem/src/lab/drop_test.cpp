// powderbench drop — one particle dropped on a Perspex plate from the box height; the
// measured restitution (rebound / impact speed of the centre of mass) and rebound height.
#include <fmt/format.h>

#include <cmath>
#include <random>

#include "lab_common.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"

namespace pb::dem::lab {

nlohmann::json run_drop(const std::filesystem::path& config, const LabOptions& o) {
  auto [sc, c] = load_lab_config(config, "drop", o);
  c.allow({"shape", "material", "plate_material", "height", "impact_velocity", "orientation", "scale", "max_time"});
  const double scale = c.positive("scale", 1.0);
  scale_shapes(sc, scale);
  Particle p;
  p.shape = shape_index(sc, c.text("shape"), c, "shape");
  p.material = material_index(sc, c.text("material"), c, "material");
  const int plate = material_index(sc, c.text("plate_material"), c, "plate_material");
  if (c.has("orientation")) {
    const auto q = c.numbers("orientation");
    if (q.size() != 4) c.fail("orientation", "must be a quaternion [w, x, y, z]");
    p.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  } else {  // a random orientation from the seed, so replicates sample the clump's poses
    std::mt19937_64 rng(sc.seed);
    std::normal_distribution<double> n(0.0, 1.0);
    p.orientation = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
  }
  // Lowest point of the particle in its start orientation.
  double lowest = 0;
  for (const auto& s : sc.shapes[p.shape].spheres)
    lowest = std::min(lowest, (p.orientation * s.centre).z() - s.radius);
  const double g = sc.gravity.norm();
  double height = c.positive("height", 0.2);
  if (c.has("impact_velocity")) {  // start just clear of the plate with that speed
    const double v = c.positive("impact_velocity", 1.0);
    height = 1e-3 * sc.shapes[p.shape].bounding_radius();
    p.velocity = {0, 0, -std::sqrt(v * v - 2 * g * height)};
  }
  p.position = {0, 0, height - lowest};
  sc.particles.push_back(p);
  Wall w;
  w.kind = Wall::Kind::plane;
  w.name = "plate";
  w.material = plate;
  sc.walls.push_back(w);
  const double max_time = c.positive("max_time", std::sqrt(2 * height / g) * 3 + 0.05);
  sc.duration = max_time;
  sc.check();
  Simulation sim(std::move(sc));
  const double z_start = sim.bodies().x[0].z();
  double v_in = 0, v_out = 0, t_contact = -1, t_release = -1, z_contact = 0, z_apex = 0;
  const bool done = run_checked(sim, sim.dt(), max_time, o.progress, "drop", [&] {
    const double vz = sim.bodies().v[0].z(), z = sim.bodies().x[0].z();
    const bool touching = sim.contact_count() > 0;
    if (t_contact < 0) {
      if (touching) t_contact = sim.time(), z_contact = z;
      else v_in = vz;
      return false;
    }
    if (t_release < 0) {
      if (!touching) t_release = sim.time(), v_out = vz, z_apex = z;
      return false;
    }
    z_apex = std::max(z_apex, z);
    return vz <= 0 || touching;  // apex of the first rebound (or a second contact)
  });
  if (t_contact < 0) throw Error(fmt::format("{}: drop: the particle never reached the plate in {} s", config.string(), max_time));
  const double e = -v_out / v_in;
  nlohmann::json r = {{"test", "drop"},
                      {"config", config.string()},
                      {"drop_height", height},
                      {"impact_velocity", -v_in},
                      {"rebound_velocity", v_out},
                      {"restitution", e},
                      {"rebound_height", z_apex - z_contact},
                      {"restitution_from_height", std::sqrt(std::max(0.0, z_apex - z_contact) / std::max(1e-30, z_start - z_contact))},
                      {"contact_time", t_release >= 0 ? nlohmann::json(t_release - t_contact) : nlohmann::json(nullptr)},
                      {"completed", done},
                      {"run", run_json(sim)}};
  write_final_state(o.out_dir, sim);
  write_report(o.out_dir, "drop", r);
  log::info("drop: impact {:.3f} m/s, rebound {:.3f} m/s, restitution {:.4f}", -v_in, v_out, e);
  return r;
}

}  // namespace pb::dem::lab
