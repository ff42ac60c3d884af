#include "segregation_setup.hpp"

#include <fmt/format.h>

#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/imaging/pixel_bins.hpp"

namespace pb::lab {
namespace {

std::vector<imaging::PaletteEntry> read_colours(const ConfigNode& c, const char* key, const dem::Scenario& s) {
  std::vector<imaging::PaletteEntry> out;
  if (!c.has(key)) return out;
  for (const auto& [name, node] : c.sub(key).entries()) {
    s.materials.index(name, c.where(std::string(key) + "." + name));
    out.push_back({name, imaging::parse_colour(node.as_text(), c.where(std::string(key) + "." + name))});
  }
  return out;
}

/// bin_mm or grid, min_fill.
imaging::BinOptions read_bins(const ConfigNode& c) {
  imaging::BinOptions b;
  b.bin_mm = c.positive("bin_mm", 10.0);
  if (c.has("grid")) b.grid = imaging::parse_grid(c.text("grid"), c.where("grid"));
  b.min_fill = c.number("min_fill", 0.5);
  if (!(b.min_fill >= 0 && b.min_fill <= 1)) c.fail("min_fill", "must be between 0 and 1");
  return b;
}

int count(const ConfigNode& c, const char* key, int def) {
  const long v = c.integer(key, def);
  if (v < 1 || v > 10000) c.fail(key, "must be a whole number from 1 to 10000");
  return static_cast<int>(v);
}

}  // namespace

imaging::SegregationOptions read_segregation(const ConfigNode& c, const dem::Scenario& s) {
  c.allow({"colours", "front_view", "layers", "whole", "min_particles", "draws", "seed", "photo"});
  imaging::SegregationOptions o;
  o.colours = read_colours(c, "colours", s);
  if (c.is_false("front_view")) {
    o.front_view = false;
  } else {
    const ConfigNode f = c.sub("front_view");
    f.allow({"px_per_mm", "bin_mm", "grid", "min_fill", "slab_mm"});
    o.px_per_mm = f.positive("px_per_mm", 10.0);
    if (o.px_per_mm > 200) f.fail("px_per_mm", "above 200 px/mm (a 191 mm box would be 38,000 px wide)");
    o.bins = read_bins(f);
    o.slab = 1e-3 * f.positive("slab_mm", 2.0);
  }
  const ConfigNode l = c.sub("layers");
  l.allow({"thickness_mm", "bins_x", "bins_z"});
  o.layer_thickness = 1e-3 * l.positive("thickness_mm", 2.0);
  o.layer_bins = {count(l, "bins_x", 10), count(l, "bins_z", 5)};
  const ConfigNode w = c.sub("whole");
  w.allow({"bins"});
  if (w.has("bins")) {
    const auto b = w.numbers("bins");
    if (b.size() != 3 || b[0] < 1 || b[1] < 1 || b[2] < 1 || b[0] * b[1] * b[2] > 1e6)
      w.fail("bins", "must be three positive counts [nx, ny, nz]");
    o.whole_bins = {static_cast<int>(b[0]), static_cast<int>(b[1]), static_cast<int>(b[2])};
  }
  o.min_particles = count(c, "min_particles", 10);
  o.draws = count(c, "draws", 100);
  o.seed = static_cast<std::uint64_t>(c.integer("seed", 1));
  if (c.has("photo")) {
    const ConfigNode p = c.sub("photo");
    p.allow({"file", "px_per_mm", "colours", "background", "classify", "mix_gamma", "tolerance"});
    imaging::SegregationPhoto photo;
    photo.file = p.file_path("file");
    photo.px_per_mm = p.positive("px_per_mm");
    photo.classify.materials = read_colours(p, "colours", s);
    if (p.has("background")) photo.classify.background = imaging::parse_colour(p.text("background"), p.where("background"));
    photo.classify.method = imaging::parse_classification(p.text("classify", "unmix"), p.where("classify"));
    photo.classify.mix_gamma = p.positive("mix_gamma", photo.classify.mix_gamma);
    photo.classify.tolerance = p.positive("tolerance", photo.classify.tolerance);
    o.photo = photo;
  }
  return o;
}

namespace {

/// Scenario material → index in a table's material list, in order of first appearance (as
/// the CSV readers number them).
class MaterialIndex {
 public:
  MaterialIndex(const dem::MaterialTable& mats, std::vector<std::string>& names)
      : mats_(mats), names_(names), index_(mats.size(), -1) {}
  int operator()(int material) {
    int& m = index_[material];
    if (m < 0) {
      m = static_cast<int>(names_.size());
      names_.push_back(mats_.material(material).name);
    }
    return m;
  }

 private:
  const dem::MaterialTable& mats_;
  std::vector<std::string>& names_;
  std::vector<int> index_;
};

}  // namespace

imaging::SphereTable sphere_table(const dem::Simulation& sim) {
  const auto& b = sim.bodies();
  const auto& e = sim.elements();
  imaging::SphereTable t;
  MaterialIndex index(sim.scenario().materials, t.materials);
  t.spheres.reserve(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    const int i = e.body[k];
    t.spheres.push_back({static_cast<long>(b.id[i]), index(b.material[i]), e.x[k], e.r[k]});
  }
  return t;
}

imaging::ParticleSet particle_set(const dem::Simulation& sim) {
  const auto& b = sim.bodies();
  imaging::ParticleSet set;
  set.mass_basis = "particle mass";
  MaterialIndex index(sim.scenario().materials, set.materials);
  for (std::size_t i = 0; i < b.size(); ++i)
    set.particles.push_back({static_cast<long>(b.id[i]), index(b.material[i]), b.x[i], b.mass[i]});
  return set;
}

nlohmann::json analyse_state(const dem::Simulation& sim, imaging::SegregationOptions o, const Eigen::AlignedBox3d& region,
                             const std::optional<std::filesystem::path>& out_dir) {
  o.region = region;
  const auto spheres = sphere_table(sim);
  const auto particles = particle_set(sim);
  try {
    const auto res = imaging::analyse_segregation(spheres, particles, o);
    if (out_dir) imaging::write_segregation(*out_dir, res);
    return res.report;
  } catch (const Error& e) {  // the run's own results stand; the analysis says why it is missing
    log::warn("{}", e.what());
    return {{"error", e.what()}};
  }
}

}  // namespace pb::lab
