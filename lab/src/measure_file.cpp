// Measurements on existing sphere tables (`powderbench measure heap|pack`), so states from
// other DEM codes go through exactly the same code as ours.
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "pb/core/state_tables.hpp"
#include "pb/core/error.hpp"
#include "pb/lab/heap_profile.hpp"
#include "pb/lab/lab_tests.hpp"
#include "pb/lab/packing.hpp"
#include "lab_common.hpp"

namespace pb::lab {

namespace {

std::vector<Sphere> read_spheres(const std::filesystem::path& path) {
  std::vector<Sphere> s;
  for (const auto& row : state::read_spheres_table(path)) s.push_back({row.x, row.r});
  return s;
}

}  // namespace

nlohmann::json measure_heap_file(const std::filesystem::path& path, double width, double column, double z_max) {
  std::vector<Sphere> in;
  double dmax = 0;
  for (const auto& s : read_spheres(path))
    if (s.centre.x() >= 0 && s.centre.x() <= width && s.centre.z() < z_max) in.push_back(s), dmax = std::max(dmax, 2 * s.radius);
  if (in.empty()) throw Error(fmt::format("{}: no spheres inside x ∈ [0, {}] below z = {}", path.string(), width, z_max));
  if (column <= 0) column = 2 * dmax;
  const auto a = angle_of_repose(surface_profile(in, 0.0, width, column, 0.0));
  return {{"source", path.string()},          {"spheres", in.size()},
          {"column_width", column},           {"angle_of_repose_deg", a.angle_deg},
          {"angle_of_repose_fit_deg", a.fit_angle_deg}, {"left", slope_json(a.left)},
          {"right", slope_json(a.right)},      {"heap_height", a.height},
          {"heap_peak_x", a.peak_x},          {"profile_area", a.area},
          {"units", {{"angles", "deg"}, {"lengths", "m"}, {"profile_area", "m^2"}}}};
}

nlohmann::json measure_pack_file(const std::filesystem::path& path, double radius, double x0, double y0, double margin) {
  const auto spheres = read_spheres(path);
  double dmax = 0;
  std::vector<Sphere> shifted;
  for (const auto& s : spheres) {
    dmax = std::max(dmax, 2 * s.radius);
    shifted.push_back({s.centre - Eigen::Vector3d(x0, y0, 0), s.radius});
  }
  if (margin <= 0) margin = 3 * dmax;
  const double h = fill_height(shifted, radius - 2 * dmax, 2 * dmax);
  const Region core = cylinder_core(radius, h, margin, path.string());
  std::vector<double> vol;
  for (const auto& s : shifted) vol.push_back(4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius);
  const Packing p = measure_packing(shifted, vol, vol, core);
  double total = 0;
  for (double v : vol) total += v;
  return {{"source", path.string()},
          {"spheres", spheres.size()},
          {"fill_height", h},
          {"solid_fraction_core", p.solid_fraction},
          {"solid_fraction_total", total / (std::numbers::pi * radius * radius * h)},
          {"core", {{"radius", core.radius}, {"z0", core.z0}, {"z1", core.z1}}},
          {"units", {{"lengths", "m"}, {"solid_fraction", "1"}}}};
}

}  // namespace pb::lab
