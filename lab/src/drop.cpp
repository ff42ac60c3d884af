// drop: one particle dropped on a Perspex plate; restitution from the rebound.
#include "pb/lab/drop.hpp"

#include <fmt/format.h>

#include <cmath>
#include <random>

#include "lab_common.hpp"
#include "pb/core/log.hpp"
#include "pb/dem/random_orientation.hpp"
#include "pb/dem/scenario_reader.hpp"

namespace pb::lab {

DropSetup read_drop_setup(const ConfigNode& c, const Scenario& s) {
  c.allow({"shape", "material", "plate_material", "height", "impact_velocity", "orientation", "scale", "max_time"});
  DropSetup d;
  d.shape = dem::shape_ref(c, "shape", s);
  d.material = dem::material_ref(c, "material", s);
  d.plate_material = dem::material_ref(c, "plate_material", s);
  if (c.has("orientation")) {
    const auto q = c.numbers("orientation");
    if (q.size() != 4) c.fail("orientation", "must be a quaternion [w, x, y, z]");
    d.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  }
  d.height = c.positive("height", d.height);
  if (c.has("impact_velocity")) d.impact_velocity = c.positive("impact_velocity");
  d.scale = c.positive("scale", 1.0);
  d.max_time = c.positive("max_time", 0.0);
  return d;
}

DropResult run_drop(const Scenario& scenario, const DropSetup& d, const RunControl& rc) {
  const ThreadScope threads(rc.threads);
  Scenario sc = scenario;
  scale_shapes(sc, d.scale);
  Particle p;
  p.shape = d.shape;
  p.material = d.material;
  if (d.orientation) {
    p.orientation = *d.orientation;
  } else {  // a random orientation from the seed, so replicates sample the clump's poses
    std::mt19937_64 rng(sc.seed);
    p.orientation = dem::random_orientation(rng);
  }
  double lowest = 0;  // of the particle in its start orientation
  for (const auto& s : sc.shapes[p.shape].spheres) lowest = std::min(lowest, (p.orientation * s.centre).z() - s.radius);
  const double g = sc.gravity.norm();
  double height = d.height;
  if (d.impact_velocity) {  // start just clear of the plate with that speed
    const double v = *d.impact_velocity;
    height = 1e-3 * sc.shapes[p.shape].bounding_radius();
    p.velocity = {0, 0, -std::sqrt(v * v - 2 * g * height)};
  }
  p.position = {0, 0, height - lowest};
  sc.particles.push_back(p);
  Wall w;
  w.kind = Wall::Kind::plane;
  w.name = "plate";
  w.material = d.plate_material;
  sc.walls.push_back(w);
  const double max_time = d.max_time > 0 ? d.max_time : std::sqrt(2 * height / g) * 3 + 0.05;
  sc.duration = max_time;
  sc.check();
  Simulation sim(std::move(sc));
  const double z_start = sim.bodies().x[0].z();
  double v_in = 0, v_out = 0, t_contact = -1, t_release = -1, z_contact = 0, z_apex = 0;
  DropResult r;
  r.completed = run_checked(sim, sim.dt(), max_time, rc, "drop", [&] {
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
  if (t_contact < 0) throw Error(fmt::format("drop: the particle never reached the plate in {} s", max_time));
  r.drop_height = height;
  r.impact_velocity = -v_in;
  r.rebound_velocity = v_out;
  r.restitution = -v_out / v_in;
  r.rebound_height = z_apex - z_contact;
  r.restitution_from_height = std::sqrt(std::max(0.0, z_apex - z_contact) / std::max(1e-30, z_start - z_contact));
  if (t_release >= 0) r.contact_time = t_release - t_contact;
  r.run = run_summary(sim);
  if (rc.out_dir) write_final_state(*rc.out_dir, sim);
  log::info("drop: impact {:.3f} m/s, rebound {:.3f} m/s, restitution {:.4f}", r.impact_velocity, v_out, r.restitution);
  return r;
}

nlohmann::json to_json(const DropResult& r) {
  return {{"test", "drop"},
          {"drop_height", r.drop_height},
          {"impact_velocity", r.impact_velocity},
          {"rebound_velocity", r.rebound_velocity},
          {"restitution", r.restitution},
          {"rebound_height", r.rebound_height},
          {"restitution_from_height", r.restitution_from_height},
          {"contact_time", optional_json(r.contact_time)},
          {"completed", r.completed},
          {"run", to_json(r.run)},
          {"units", {{"lengths", "m"}, {"velocities", "m/s"}, {"time", "s"}}}};
}

}  // namespace pb::lab
