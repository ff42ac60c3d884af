#pragma once
/// Particle data read back from the DEM's CSV outputs: the element-sphere table
/// (`particle,material,x,y,z,r`) and the particle table (`id,material,x,y,z,…,mass`).
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace pb::imaging {

struct ElementSphere {
  long particle = 0;
  int material = 0;  ///< index into SphereTable::materials
  Eigen::Vector3d centre;
  double radius = 0;
};

struct SphereTable {
  std::vector<std::string> materials;  ///< in order of first appearance
  std::vector<ElementSphere> spheres;
  int material_index(const std::string& name) const;  ///< -1 if absent
};

/// Reads `particle,material,x,y,z,r` (SI units). Throws pb::Error naming file and line.
SphereTable read_sphere_table(const std::filesystem::path& path);

/// One particle (rigid body) for bin counting.
struct ParticleRecord {
  long id = 0;
  int material = 0;
  Eigen::Vector3d position;  ///< centre of mass (particle table) or volume centroid of its spheres
  double mass = 0;           ///< mass (particle table) or volume × density
};

struct ParticleSet {
  std::vector<std::string> materials;
  std::vector<ParticleRecord> particles;
  std::string mass_basis;  ///< how `mass` was obtained, for the report
};

/// Reads either a particle table (has `id` and `mass` columns) or an element-sphere table
/// (grouped by `particle`: volume-weighted centroid, mass = Σ 4/3 π r³ × density, the
/// density per material from `densities` or 1 when absent — then fractions are by
/// sphere volume, which `mass_basis` says).
ParticleSet read_particles(const std::filesystem::path& path,
                           const std::vector<std::pair<std::string, double>>& densities = {});

/// Groups an element-sphere table into particles (see read_particles).
ParticleSet particles_from_spheres(const SphereTable& table,
                                   const std::vector<std::pair<std::string, double>>& densities = {});

}  // namespace pb::imaging
