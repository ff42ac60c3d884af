// particles: [{shape, material, scale, position, velocity, angular_velocity, orientation}];
// factories: [{shape, material, count | mass_rate + total_mass, region, velocity, start, size}].
#include <fmt/format.h>

#include "pb/dem/scenario_reader.hpp"
#include "scenario_sections.hpp"

namespace pb::dem {

int shape_ref(const ConfigNode& n, std::string_view k, const Scenario& s) {
  const std::string name = n.text(k);
  if (const int i = s.shape_index(name); i >= 0) return i;
  n.fail(std::string(k), fmt::format("unknown shape '{}' (define it under shapes:)", name));
}

int material_ref(const ConfigNode& n, std::string_view k, const Scenario& s) {
  return s.materials.index(n.text(k), n.where(k));
}

Factory read_factory(const ConfigNode& n, const Scenario& s, bool with_region) {
  if (with_region) n.allow({"shape", "material", "count", "mass_rate", "total_mass", "region", "velocity", "start", "size"});
  else n.allow({"shape", "material", "count", "mass_rate", "total_mass", "start", "size"});
  Factory f;
  f.shape = shape_ref(n, "shape", s);
  f.material = material_ref(n, "material", s);
  if (n.has("count")) {
    if (n.has("mass_rate") || n.has("total_mass")) n.fail("give count, or mass_rate with total_mass, not both");
    f.count = n.integer("count");
    if (f.count <= 0) n.fail("count", "must be > 0");
  } else {
    f.mass_rate = n.positive("mass_rate");
    f.total_mass = n.positive("total_mass");
  }
  f.start = n.number("start", 0.0);
  if (n.has("size")) f.size = read_size_distribution(n.need("size"));
  // More bodies than any run here could hold is a typo (1e12 for 1e2), not a wish.
  constexpr double kMaxBodies = 1e8;
  const double body_mass = s.materials.material(f.material).density * s.shapes[f.shape].volume * f.size.mean_cube();
  if (f.count > kMaxBodies) n.fail("count", fmt::format("{} bodies is more than the {:g} a run can hold", f.count, kMaxBodies));
  if (f.total_mass / body_mass > kMaxBodies)
    n.fail("total_mass", fmt::format("{:g} kg is {:.3g} bodies of {:.3g} kg, more than the {:g} a run can hold", f.total_mass,
                                     f.total_mass / body_mass, body_mass, kMaxBodies));
  if (with_region) {
    const ConfigNode region = n.need("region");
    region.allow({"box"});
    const ConfigNode box = region.need("box");
    box.allow({"min", "max"});
    f.region_min = box.vec3("min");
    f.region_max = box.vec3("max");
    f.velocity = n.vec3("velocity", f.velocity);
  }
  return f;
}

namespace {

Eigen::Quaterniond quaternion(const ConfigNode& n) {
  if (!n.is_list() || n.size() != 4) n.fail("must be a quaternion [w, x, y, z]");
  const auto v = n.items();
  Eigen::Quaterniond q(v[0].as_number(), v[1].as_number(), v[2].as_number(), v[3].as_number());
  if (!(q.norm() > 0)) n.fail("must be non-zero");
  return q.normalized();
}

}  // namespace

void read_bodies(const ConfigNode& root, Scenario& s) {
  for (const auto& n : root.list("particles")) {
    n.allow({"shape", "material", "scale", "position", "velocity", "angular_velocity", "orientation"});
    Particle p;
    p.shape = shape_ref(n, "shape", s);
    p.material = material_ref(n, "material", s);
    p.scale = n.positive("scale", 1.0);
    p.position = n.vec3("position");
    p.velocity = n.vec3("velocity", p.velocity);
    p.angular_velocity = n.vec3("angular_velocity", p.angular_velocity);
    if (n.has("orientation")) p.orientation = quaternion(n.need("orientation"));
    s.particles.push_back(p);
  }
  for (const auto& n : root.list("factories")) s.factories.push_back(read_factory(n, s, true));
}

}  // namespace pb::dem
