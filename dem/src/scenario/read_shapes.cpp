// shapes: {NAME: {sphere: r} | {clump: file.json} | {spheres: [[x, y, z, r], …]}}, and the
// clump files shapegen writes.
#include <fmt/format.h>

#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/core/sphere.hpp"
#include "scenario_sections.hpp"

namespace pb::dem {

std::vector<Sphere> sphere_list(const ConfigNode& n) {
  if (!n.is_list() || n.size() == 0) n.fail("must be a non-empty list of [x, y, z, r]");
  std::vector<Sphere> out;
  for (const auto& e : n.items()) {
    if (!e.is_list() || e.size() != 4) e.fail("must be [x, y, z, r]");
    const auto v = e.items();
    Sphere s{{v[0].as_number(), v[1].as_number(), v[2].as_number()}, v[3].as_number()};
    if (!(s.radius > 0)) e.fail("radius must be > 0");
    out.push_back(s);
  }
  return out;
}

std::vector<Sphere> clump_file_spheres(const ConfigNode& n, const std::filesystem::path& file) {
  std::filesystem::path p = file;
  long row = 0;
  const std::string text = file.string();
  if (const auto hash = text.rfind('#'); hash != std::string::npos) {
    p = text.substr(0, hash);
    try {
      std::size_t used = 0;
      row = std::stol(text.substr(hash + 1), &used);
      if (used != text.size() - hash - 1 || row < 1) throw std::invalid_argument(text);
    } catch (const std::exception&) {
      n.fail(fmt::format("'{}': after '#' give the number of spheres of a `shape --sweep` row", text));
    }
  }
  nlohmann::json j;
  try {
    j = read_config_file(p);
  } catch (const Error& e) {
    n.fail(fmt::format("clump file: {}", e.what()));
  }
  const ConfigNode c(j, p.string(), "", p.parent_path());
  if (!c.is_map()) n.fail(fmt::format("'{}' is not a clump file (a mapping with 'spheres')", p.string()));
  if (row > 0) {
    if (!c.has("sweep") || !c.need("sweep").is_list()) n.fail(fmt::format("'{}' is not a `shape --sweep` output", p.string()));
    for (const auto& e : c.need("sweep").items())
      if (e.is_map() && e.has("n_spheres") && e.need("n_spheres").is_number() && e.integer("n_spheres") == row &&
          e.has("spheres"))
        return sphere_list(e.need("spheres"));
    n.fail(fmt::format("'{}' has no {}-sphere row", p.string(), row));
  }
  if (!c.has("spheres")) n.fail(fmt::format("clump file '{}' has no 'spheres'", p.string()));
  return sphere_list(c.need("spheres"));
}

void read_shapes(const ConfigNode& root, Scenario& s) {
  const ConfigNode shapes = root.need("shapes");
  if (!shapes.is_map()) shapes.fail("must map names to {sphere: r} | {clump: file.json} | {spheres: [...]}");
  for (const auto& [name, n] : shapes.entries()) {
    n.allow({"sphere", "clump", "spheres"});
    if (n.size() != 1) n.fail("give exactly one of sphere, clump, spheres");
    if (n.has("sphere")) {
      const double r = n.number("sphere");
      if (!(r > 0)) n.fail("sphere", "radius must be > 0");
      s.shapes.push_back(sphere_shape(name, r));
    } else {
      std::vector<Sphere> spheres = n.has("clump") ? clump_file_spheres(n.need("clump"), n.file_path("clump"))
                                                   : sphere_list(n.need("spheres"));
      const std::size_t all = spheres.size();
      if (const std::size_t buried = remove_buried_spheres(spheres))
        log::warn("{}: {}: {} of the clump's {} spheres lie inside another one (duplicates?) and are left out: they "
                  "would double contacts and the contact stiffness, not add shape",
                  n.file(), n.path(n.has("clump") ? "clump" : "spheres"), buried, all);
      s.shapes.push_back(clump_shape(name, spheres));
    }
  }
}

}  // namespace pb::dem
