#include "pb/imaging/sphere_table.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <unordered_map>

#include "pb/core/csv.hpp"
#include "pb/core/state_tables.hpp"
#include "pb/core/error.hpp"

namespace pb::imaging {
namespace {

int intern(std::vector<std::string>& names, const std::string& name) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  names.push_back(name);
  return static_cast<int>(names.size()) - 1;
}

double density_of(const std::vector<std::pair<std::string, double>>& densities, const std::string& material) {
  for (const auto& [name, rho] : densities)
    if (name == material) return rho;
  if (densities.empty()) return 1.0;
  throw Error(fmt::format("--density: no density given for material '{}'", material));
}

}  // namespace

int SphereTable::material_index(const std::string& name) const {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i] == name) return static_cast<int>(i);
  return -1;
}

SphereTable read_sphere_table(const std::filesystem::path& path) {
  SphereTable t;
  const auto rows = state::read_spheres_table(path);
  t.spheres.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].particle < 0 || rows[i].material.empty())
      throw Error(fmt::format("{}: row {}: a sphere table needs the columns {}", path.string(), i + 2, state::kSpheresHeader));
    t.spheres.push_back({rows[i].particle, intern(t.materials, rows[i].material), rows[i].x, rows[i].r});
  }
  return t;
}

ParticleSet particles_from_spheres(const SphereTable& table,
                                   const std::vector<std::pair<std::string, double>>& densities) {
  ParticleSet set;
  set.materials = table.materials;
  set.mass_basis = densities.empty() ? "element-sphere volume (no densities given)"
                                     : "element-sphere volume × material density";
  std::unordered_map<long, std::size_t> index;
  std::vector<Eigen::Vector3d> moment;
  std::vector<double> volume;
  for (const auto& s : table.spheres) {
    const auto [it, fresh] = index.try_emplace(s.particle, set.particles.size());
    if (fresh) {
      set.particles.push_back({s.particle, s.material, Eigen::Vector3d::Zero(), 0.0});
      moment.emplace_back(Eigen::Vector3d::Zero());
      volume.push_back(0.0);
    }
    const double v = 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius;
    moment[it->second] += v * s.centre;
    volume[it->second] += v;
  }
  for (std::size_t i = 0; i < set.particles.size(); ++i) {
    auto& p = set.particles[i];
    p.position = moment[i] / volume[i];
    p.mass = volume[i] * density_of(densities, set.materials[p.material]);
  }
  return set;
}

ParticleSet read_particles(const std::filesystem::path& path,
                           const std::vector<std::pair<std::string, double>>& densities) {
  const CsvTable csv = CsvTable::read(path);
  if (!(csv.has_column("id") && csv.has_column("mass"))) return particles_from_spheres(read_sphere_table(path), densities);
  const int ci = csv.column("id"), cm = csv.column("material"), cx = csv.column("x", "m"), cy = csv.column("y", "m"),
            cz = csv.column("z", "m"), cmass = csv.column("mass", "kg");
  ParticleSet set;
  set.mass_basis = "particle mass from the DEM";
  for (std::size_t i = 0; i < csv.rows(); ++i) {
    ParticleRecord p;
    p.id = std::lround(csv.number(i, ci));
    p.material = intern(set.materials, csv.text(i, cm));
    p.position = {csv.number(i, cx), csv.number(i, cy), csv.number(i, cz)};
    p.mass = csv.number(i, cmass);
    set.particles.push_back(p);
  }
  if (set.particles.empty()) throw Error(fmt::format("{}: the table has no particles", path.string()));
  return set;
}

}  // namespace pb::imaging
