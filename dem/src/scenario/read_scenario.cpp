// The scenario reader's top level: seed, gravity, time step, duration, then each section
// (read_*.cpp). Every key is checked: unknown keys, wrong types and bad values are errors
// naming the file and key path.
#include <fmt/format.h>

#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/dem/scenario_reader.hpp"
#include "scenario_sections.hpp"

namespace pb::dem {

Scenario read_scenario(const ConfigNode& root, const std::string& lab_section) {
  if (!root.is_map()) root.fail("(top level)", "must be a mapping of keys");
  std::vector<std::string> keys = {"seed",      "gravity",   "time_step", "duration", "materials",
                                   "interactions", "shapes", "particles", "factories", "walls",
                                   "output",    "domain",    "max_overlap", "normal_integration", "sphere_orientation"};
  if (!lab_section.empty()) keys.push_back(lab_section);
  root.allow(keys);
  const bool lab = !lab_section.empty();
  Scenario s;
  s.source = root.file();
  if (root.has("seed")) {
    const long seed = root.integer("seed");
    if (seed < 0) root.fail("seed", "must be >= 0");
    s.seed = static_cast<unsigned long>(seed);
  }
  s.gravity = root.vec3("gravity", s.gravity);
  if (root.has("time_step") || !lab) {
    const ConfigNode ts = root.need("time_step");
    if (ts.is_map()) {
      ts.allow({"rayleigh_fraction"});
      s.rayleigh_fraction = ts.number("rayleigh_fraction");
    } else {
      s.time_step = ts.as_number();
    }
  } else {
    s.rayleigh_fraction = 0.2;
  }
  s.duration = root.has("duration") || !lab ? root.number("duration") : 1e9;
  s.max_overlap = root.number("max_overlap", s.max_overlap);
  if (root.has("normal_integration")) {
    const std::string ni = root.text("normal_integration");
    if (ni != "substeps" && ni != "verlet")
      root.fail("normal_integration", fmt::format("must be substeps or verlet, not '{}'", ni));
    s.substep_normal = ni == "substeps";
  }
  s.sphere_orientation = root.boolean("sphere_orientation", s.sphere_orientation);
  read_materials(root, s);
  read_shapes(root, s);
  read_bodies(root, s);
  read_walls(root, s);
  read_output(root, s);
  s.check();
  for (const std::string& w : implausible_wall_sizes(s)) log::warn("{}", w);
  return s;
}

Scenario load_scenario(const std::filesystem::path& path) { return read_scenario(load_scenario_node(path)); }

std::vector<Sphere> load_clump_file(const std::filesystem::path& path) {
  const ConfigNode n(path.string(), path.string(), "clump", path.parent_path());
  return clump_file_spheres(n, path);
}

}  // namespace pb::dem
