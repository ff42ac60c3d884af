#include "pb/lab/packing.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <numbers>

#include "pb/core/error.hpp"

namespace pb::lab {
namespace {

/// Points of a 20³ lattice inside the unit ball (cell centres), computed once.
const std::vector<Eigen::Vector3d>& ball_lattice() {
  static const std::vector<Eigen::Vector3d> pts = [] {
    std::vector<Eigen::Vector3d> v;
    constexpr int n = 20;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector3d p(-1 + (2 * i + 1.0) / n, -1 + (2 * j + 1.0) / n, -1 + (2 * k + 1.0) / n);
          if (p.squaredNorm() <= 1) v.push_back(p);
        }
    return v;
  }();
  return pts;
}

/// Signed distance-like clearance: > r means the ball is fully inside, < −r fully outside.
double clearance(const Eigen::Vector3d& c, const Region& r) {
  if (r.kind == Region::Kind::box) {
    const Eigen::Vector3d lo = c - r.box.min(), hi = r.box.max() - c;
    const double inside = std::min(lo.minCoeff(), hi.minCoeff());
    if (inside >= 0) return inside;
    return -r.box.exteriorDistance(c);
  }
  const double rho = (c.head<2>() - r.axis).norm();
  const double radial = r.radius - rho, vertical = std::min(c.z() - r.z0, r.z1 - c.z());
  if (radial >= 0 && vertical >= 0) return std::min(radial, vertical);
  const double out_r = std::max(0.0, -radial), out_z = std::max(0.0, -vertical);
  return -std::hypot(out_r, out_z);
}

}  // namespace

bool Region::contains(const Eigen::Vector3d& p) const {
  if (kind == Kind::box) return box.contains(p);
  return (p.head<2>() - axis).norm() <= radius && p.z() >= z0 && p.z() <= z1;
}

double Region::volume() const {
  if (kind == Kind::box) return box.volume();
  return std::numbers::pi * radius * radius * (z1 - z0);
}

double fraction_inside(const Sphere& s, const Region& r) {
  const double c = clearance(s.centre, r);
  if (c >= s.radius) return 1.0;
  if (c <= -s.radius) return 0.0;
  const auto& pts = ball_lattice();
  long in = 0;
  for (const auto& p : pts) in += r.contains(s.centre + s.radius * p) ? 1 : 0;
  return static_cast<double>(in) / pts.size();
}

Packing measure_packing(const std::vector<Sphere>& spheres, const std::vector<double>& mass,
                        const std::vector<double>& solid_volume, const Region& region) {
  Packing p;
  p.region_volume = region.volume();
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const double f = fraction_inside(spheres[i], region);
    p.mass += f * mass[i];
    p.solid_volume += f * solid_volume[i];
  }
  p.bulk_density = p.mass / p.region_volume;
  p.solid_fraction = p.solid_volume / p.region_volume;
  return p;
}

double fill_height(const std::vector<Sphere>& spheres, double radius, double column) {
  std::map<std::pair<long, long>, double> top;
  for (const auto& s : spheres) {
    const auto key = std::make_pair(std::lround(std::floor(s.centre.x() / column)), std::lround(std::floor(s.centre.y() / column)));
    auto [it, fresh] = top.try_emplace(key, s.centre.z() + s.radius);
    if (!fresh) it->second = std::max(it->second, s.centre.z() + s.radius);
  }
  double sum = 0;
  long n = 0;
  for (const auto& [k, z] : top) {
    const double cx = (k.first + 0.5) * column, cy = (k.second + 0.5) * column;
    if (std::hypot(cx, cy) <= radius) sum += z, ++n;
  }
  return n ? sum / n : 0.0;
}

Region cylinder_core(double radius, double h, double margin, const std::string& what) {
  if (h <= 2 * margin || radius <= margin)
    throw Error(fmt::format("{}: the bed ({:.3g} mm deep) is too shallow or narrow for a core region {:.3g} mm from the "
                            "walls; pour more or lower the core margin",
                            what, h * 1e3, margin * 1e3));
  Region core;
  core.kind = Region::Kind::cylinder;
  core.radius = radius - margin;
  core.z0 = margin;
  core.z1 = h - margin;
  return core;
}

}  // namespace pb::lab
