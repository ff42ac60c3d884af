#include <fmt/format.h>

#include "pb/core/atomic_file.hpp"
#include "pb/core/point_cloud_vtp.hpp"
#include "pb/core/state_tables.hpp"
#include "pb/dem/run.hpp"

namespace pb::dem {

void write_particles_csv(const std::filesystem::path& path, const Simulation& sim) {
  const auto& b = sim.bodies();
  const auto& sc = sim.scenario();
  write_file_atomic(path, [&](std::ostream& os) {
    os << state::kParticlesHeader << "\n";
    for (std::size_t i = 0; i < b.size(); ++i) {
      const auto& q = b.q[i];
      os << fmt::format("{},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.17g}\n",
                        b.id[i], sc.shapes[b.shape[i]].name, sc.materials.material(b.material[i]).name, b.x[i].x(),
                        b.x[i].y(), b.x[i].z(), q.w(), q.x(), q.y(), q.z(), b.v[i].x(), b.v[i].y(), b.v[i].z(),
                        b.omega[i].x(), b.omega[i].y(), b.omega[i].z(), b.mass[i], b.scale[i]);
    }
  });
}

void write_spheres_csv(const std::filesystem::path& path, const Simulation& sim) {
  const auto& b = sim.bodies();
  const auto& e = sim.elements();
  const auto& sc = sim.scenario();
  write_file_atomic(path, [&](std::ostream& os) {
    os << state::kSpheresHeader << "\n";
    for (std::size_t k = 0; k < e.size(); ++k) {
      const int i = e.body[k];
      os << fmt::format("{},{},{:.9g},{:.9g},{:.9g},{:.9g}\n", b.id[i], sc.materials.material(b.material[i]).name,
                        e.x[k].x(), e.x[k].y(), e.x[k].z(), e.r[k]);
    }
  });
}

void write_spheres_vtp(const std::filesystem::path& path, const Simulation& sim) {
  const auto& b = sim.bodies();
  const auto& e = sim.elements();
  PointCloud cloud;
  cloud.points = e.x;
  std::vector<Eigen::Vector3d> velocity(e.size());
  std::vector<int> particle(e.size()), material(e.size());
  std::vector<double> diameter(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    velocity[k] = b.v[e.body[k]];
    particle[k] = static_cast<int>(b.id[e.body[k]]);
    material[k] = b.material[e.body[k]];
    diameter[k] = 2.0 * e.r[k];
  }
  std::vector<std::string> names;  // material_names[id]: the name of `material` id
  for (std::size_t m = 0; m < sim.scenario().materials.size(); ++m) names.push_back(sim.scenario().materials.material(m).name);
  cloud.field_strings = {{"material_names", names}};
  cloud.scalars = {{"radius", e.r}, {"diameter", diameter}};
  cloud.vectors = {{"velocity", velocity}};
  cloud.integers = {{"particle", particle}, {"material", material}};
  cloud.active_scalars = "radius";
  write_point_cloud_vtp(path, cloud);
}

void write_pvd(const std::filesystem::path& path, const std::vector<std::pair<double, std::string>>& entries) {
  write_file_atomic(path, [&](std::ostream& os) {
    os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
          "  <Collection>\n";
    for (const auto& [t, file] : entries)
      os << fmt::format("    <DataSet timestep=\"{:.9g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, file);
    os << "  </Collection>\n</VTKFile>\n";
  });
}

}  // namespace pb::dem
