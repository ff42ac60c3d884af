#include "pb/dem/scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pb/core/error.hpp"
#include "pb/core/mass_properties.hpp"

namespace pb::dem {

double Shape::min_radius() const {
  double r = 1e300;
  for (const auto& s : spheres) r = std::min(r, s.radius);
  return r;
}
double Shape::max_radius() const {
  double r = 0.0;
  for (const auto& s : spheres) r = std::max(r, s.radius);
  return r;
}
double Shape::bounding_radius() const {
  double r = 0.0;
  for (const auto& s : spheres) r = std::max(r, s.centre.norm() + s.radius);
  return r;
}

Shape sphere_shape(const std::string& name, double r) {
  Shape s;
  s.name = name;
  s.spheres = {Sphere{Eigen::Vector3d::Zero(), r}};
  s.volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  s.inertia = Eigen::Vector3d::Constant(0.4 * s.volume * r * r);
  return s;
}

Shape clump_shape(const std::string& name, const std::vector<Sphere>& spheres) {
  if (spheres.size() == 1) {
    Shape s = sphere_shape(name, spheres[0].radius);
    return s;
  }
  const MassProperties mp = sphere_union_mass_properties(spheres, 64);
  const PrincipalFrame f = principal_frame(mp);
  Shape s;
  s.name = name;
  s.volume = mp.volume;
  s.inertia = f.moments;
  for (const auto& sp : spheres) s.spheres.push_back({f.rotation.transpose() * (sp.centre - f.translation), sp.radius});
  return s;
}

Eigen::Vector3d Motion::displacement(double t) const {
  if (kind == Kind::none || t <= start) return Eigen::Vector3d::Zero();
  if (kind == Kind::translate) return velocity * (t - start);
  return amplitude * std::sin(2.0 * std::numbers::pi * frequency * (t - start)) * axis.normalized();
}

Eigen::Vector3d Motion::velocity_at(double t) const {
  if (kind == Kind::none || t <= start) return Eigen::Vector3d::Zero();
  if (kind == Kind::translate) return velocity;
  const double w = 2.0 * std::numbers::pi * frequency;
  return amplitude * w * std::cos(w * (t - start)) * axis.normalized();
}

double Spin::rate_at(double t) const {
  if (rate.empty() || t <= rate.front()[0]) return 0.0;
  if (t >= rate.back()[0]) return rate.back()[1];
  const auto next = std::upper_bound(rate.begin(), rate.end(), t, [](double x, const auto& row) { return x < row[0]; });
  const auto& [t1, w1] = *next;
  const auto& [t0, w0] = *(next - 1);
  return w0 + (w1 - w0) * (t - t0) / (t1 - t0);
}

double Spin::angle_at(double t) const {
  if (rate.empty() || t <= rate.front()[0]) return 0.0;
  double theta = 0.0;  // exact for a piecewise-linear rate: trapezoids
  for (std::size_t k = 0; k + 1 < rate.size() && rate[k][0] < t; ++k) {
    const double t1 = std::min(t, rate[k + 1][0]);
    theta += 0.5 * (rate[k][1] + rate_at(t1)) * (t1 - rate[k][0]);
  }
  if (t > rate.back()[0]) theta += rate.back()[1] * (t - rate.back()[0]);
  return theta;
}

Eigen::Matrix3d Motion::rotation(double t) const {
  if (!spin.active()) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(spin.angle_at(t), spin.axis).toRotationMatrix();
}

Eigen::Isometry3d Motion::pose(double t) const {
  const Eigen::Matrix3d R = rotation(t);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = spin.pivot + displacement(t) - R * spin.pivot;
  return T;
}

Eigen::Vector3d Motion::angular_velocity(double t) const {
  return spin.active() ? Eigen::Vector3d(spin.rate_at(t) * spin.axis) : Eigen::Vector3d::Zero();
}

Eigen::Vector3d Motion::surface_velocity(double t, const Eigen::Vector3d& x) const {
  const Eigen::Vector3d u = displacement(t);
  return velocity_at(t) + angular_velocity(t).cross(x - spin.pivot - u);
}

namespace {

/// A spin's table and axis; a plane or cylinder (infinite, analytic) may turn only about a
/// line that maps it onto itself, a box not at all.
void check_spin(const Wall& wall, const std::string& key) {
  const Spin& sp = wall.motion.spin;
  auto fail = [&](const std::string& why) { throw Error(fmt::format("{}: {}", key, why)); };
  if (!(std::abs(sp.axis.norm() - 1.0) < 1e-9)) fail("axis must be a unit vector");
  if (!sp.pivot.allFinite()) fail("point must be finite");
  for (std::size_t k = 0; k < sp.rate.size(); ++k) {
    if (!std::isfinite(sp.rate[k][0]) || !std::isfinite(sp.rate[k][1])) fail("rates and times must be finite");
    if (k > 0 && !(sp.rate[k][0] > sp.rate[k - 1][0])) fail("the table's times must increase");
  }
  const double along = wall.normal.norm() > 0 ? std::abs(sp.axis.dot(wall.normal.normalized())) : 0.0;
  switch (wall.kind) {
    case Wall::Kind::box: fail("a box wall cannot rotate (use a mesh)"); break;
    case Wall::Kind::plane:
      if (along < 1 - 1e-9) fail("an infinite plane turns only about its normal (use a rectangle or mesh)");
      break;
    case Wall::Kind::cylinder: {
      const Eigen::Vector3d a = wall.normal.normalized(), off = sp.pivot - wall.point;
      if (along < 1 - 1e-9 || (off - off.dot(a) * a).norm() > 1e-9 * wall.radius)
        fail("a cylinder turns only about its own axis (the point on it; use a mesh otherwise)");
      break;
    }
    case Wall::Kind::mesh: break;
  }
}

}  // namespace

double rayleigh_time(double radius, const Material& m) {
  return std::numbers::pi * radius * std::sqrt(m.density / m.shear_modulus) / (0.1631 * m.poisson + 0.8766);
}

namespace {

/// The extreme scales of each shape's bodies: [smallest, largest] over its particles and
/// factories (a shape no body uses yet: 1, as bodies added later are).
std::vector<std::array<double, 2>> scale_range(const Scenario& s) {
  std::vector<std::array<double, 2>> r(s.shapes.size(), {1e300, 0.0});
  auto take = [&](int shape, double lo, double hi) {
    if (shape < 0 || shape >= static_cast<int>(r.size())) return;
    r[shape][0] = std::min(r[shape][0], lo);
    r[shape][1] = std::max(r[shape][1], hi);
  };
  for (const auto& p : s.particles) take(p.shape, p.scale, p.scale);
  for (const auto& f : s.factories) take(f.shape, f.size.lowest(), f.size.highest());
  for (auto& x : r)
    if (x[1] == 0.0) x = {1.0, 1.0};
  return r;
}

}  // namespace

double largest_element_radius(const Scenario& s) {
  const auto range = scale_range(s);
  double r = 0.0;
  for (std::size_t k = 0; k < s.shapes.size(); ++k) r = std::max(r, s.shapes[k].max_radius() * std::max(1.0, range[k][1]));
  return r;
}

double smallest_element_radius(const Scenario& s) {
  const auto range = scale_range(s);
  double r = 1e300;
  for (std::size_t k = 0; k < s.shapes.size(); ++k) r = std::min(r, s.shapes[k].min_radius() * range[k][0]);
  return r;
}

std::vector<std::string> implausible_wall_sizes(const Scenario& s) {
  std::vector<std::string> out;
  if (s.shapes.empty()) return out;
  const double d = 2.0 * largest_element_radius(s);
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const Wall& wall = s.walls[w];
    if (wall.kind != Wall::Kind::mesh || wall.mesh.vertices.empty() || !(d > 0)) continue;
    Eigen::AlignedBox3d box;
    for (const auto& v : wall.mesh.vertices) box.extend(v);
    const double size = box.sizes().maxCoeff();
    std::string name = fmt::format("walls[{}]", w);
    if (!wall.name.empty() && wall.name != name) name += fmt::format(" ('{}')", wall.name);
    if (size < d)
      out.push_back(fmt::format("{}: the mesh is {:.3g} mm across, less than one {:.3g} mm particle: are its units right?",
                                name, 1e3 * size, 1e3 * d));
    else if (size > 1e4 * d)
      out.push_back(fmt::format("{}: the mesh is {:.3g} m across, {:.0f} particles of {:.3g} mm: are its units right?", name,
                                size, size / d, 1e3 * d));
  }
  return out;
}

double resolve_time_step(const Scenario& s) {
  if (s.time_step > 0.0) return s.time_step;
  double tr = 1e300;
  std::vector<char> used_pair(s.shapes.size() * s.materials.size(), 0);
  auto consider = [&](int shape, int mat, double scale) {
    tr = std::min(tr, rayleigh_time(s.shapes[shape].min_radius() * scale, s.materials.material(mat)));
  };
  for (const auto& p : s.particles) consider(p.shape, p.material, p.scale);
  for (const auto& f : s.factories) consider(f.shape, f.material, f.size.lowest());
  if (tr == 1e300)
    for (std::size_t sh = 0; sh < s.shapes.size(); ++sh)
      for (std::size_t m = 0; m < s.materials.size(); ++m) consider(static_cast<int>(sh), static_cast<int>(m), 1.0);
  return s.rayleigh_fraction * tr;
}

void Scenario::check() const {
  const std::string where = source.empty() ? "scenario" : source.string();
  auto fail = [&](const std::string& msg) { throw Error(fmt::format("{}: {}", where, msg)); };
  if (!(duration > 0) || !std::isfinite(duration)) fail("duration must be > 0 (s)");
  if (!(time_step > 0) && !(rayleigh_fraction > 0 && rayleigh_fraction <= 1))
    fail("time_step must be > 0 (s) or {rayleigh_fraction: f} with 0 < f <= 1");
  if (!gravity.allFinite()) fail("gravity must be finite");
  if (shapes.empty()) fail("shapes: at least one shape is needed");
  for (const auto& s : shapes)
    for (const auto& sp : s.spheres)
      if (!(sp.radius > 0) || !sp.centre.allFinite()) fail(fmt::format("shapes.{}: spheres need r > 0 and finite centres", s.name));
  std::vector<int> used_materials;
  auto use = [&](int m) {
    if (std::find(used_materials.begin(), used_materials.end(), m) == used_materials.end()) used_materials.push_back(m);
  };
  for (const auto& p : particles) use(p.material);
  for (const auto& f : factories) use(f.material);
  std::vector<int> particle_materials = used_materials;
  materials.require_pairs(particle_materials, where + ": interactions");
  for (std::size_t w = 0; w < walls.size(); ++w)
    for (int m : particle_materials)
      if (!materials.has_pair(m, walls[w].material))
        fail(fmt::format("interactions: no interaction for the material pair [{}, {}] (walls[{}])",
                         materials.material(m).name, materials.material(walls[w].material).name, w));
  for (std::size_t i = 0; i < factories.size(); ++i) {
    const auto& f = factories[i];
    if (!f.count_mode() && !(f.mass_rate > 0 && f.total_mass > 0))
      fail(fmt::format("factories[{}]: give count > 0, or mass_rate > 0 and total_mass > 0", i));
    if (!(f.region_max.array() > f.region_min.array()).all())
      fail(fmt::format("factories[{}].region: box max must exceed min on every axis", i));
    if (!(f.size.lowest() > 0) || !std::isfinite(f.size.highest()))
      fail(fmt::format("factories[{}].size: scales must be positive and finite", i));
  }
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (!(particles[i].scale > 0) || !std::isfinite(particles[i].scale))
      fail(fmt::format("particles[{}].scale must be positive and finite", i));
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const auto& wall = walls[w];
    if (wall.kind == Wall::Kind::plane && !(wall.normal.norm() > 0)) fail(fmt::format("walls[{}].plane.normal must be non-zero", w));
    if (wall.kind == Wall::Kind::cylinder && !(wall.radius > 0 && wall.normal.norm() > 0))
      fail(fmt::format("walls[{}].cylinder needs radius > 0 and a non-zero axis", w));
    if (wall.kind == Wall::Kind::box && !(wall.max.array() > wall.min.array()).all())
      fail(fmt::format("walls[{}].box: max must exceed min on every axis", w));
    if (wall.motion.kind == Motion::Kind::vibrate && !(wall.motion.frequency > 0 && wall.motion.axis.norm() > 0))
      fail(fmt::format("walls[{}].motion: vibrate needs frequency > 0 and a non-zero axis", w));
    if (wall.motion.spin.active()) check_spin(wall, fmt::format("{}: walls[{}].motion.rotate", where, w));
  }
  if (!(max_overlap > 0)) fail("max_overlap must be > 0");
}

int Scenario::shape_index(const std::string& name) const {
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (shapes[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace pb::dem
