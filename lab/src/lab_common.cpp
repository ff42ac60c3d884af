#include "lab_common.hpp"

#include <fmt/format.h>

#include <cmath>

#include "pb/core/error.hpp"
#include "pb/dem/scenario_reader.hpp"

namespace pb::lab {

Feed read_feed(const ConfigNode& section, const char* key, const Scenario& s) {
  const auto list = section.list(key);
  if (list.empty()) section.fail(key, "give at least one {shape, material, mass_rate, total_mass} (or count)");
  Feed feed;
  for (const auto& n : list) feed.push_back(dem::read_factory(n, s, false));
  return feed;
}

void add_feed(Scenario& s, const Feed& feed, const Eigen::AlignedBox3d& region, const Eigen::Vector3d& velocity) {
  for (dem::Factory f : feed) {
    f.region_min = region.min();
    f.region_max = region.max();
    f.velocity = velocity;
    s.factories.push_back(f);
  }
}

SettleSpec read_settle(const ConfigNode& section) {
  const ConfigNode c = section.sub("settle");
  c.allow({"speed", "time"});
  SettleSpec s;
  s.speed = c.positive("speed", s.speed);
  s.time = c.positive("time", s.time);
  return s;
}

void scale_shape(dem::Shape& shape, double scale) {
  if (scale == 1.0) return;
  std::vector<Sphere> scaled = shape.spheres;
  for (auto& e : scaled) e.centre *= scale, e.radius *= scale;
  shape = scaled.size() == 1 && scaled[0].centre.isZero() ? dem::sphere_shape(shape.name, scaled[0].radius)
                                                          : dem::clump_shape(shape.name, scaled);
}

void scale_shapes(Scenario& s, double scale) {
  for (auto& sh : s.shapes) scale_shape(sh, scale);
}

double highest_element_top(const Simulation& sim) {
  const auto& e = sim.elements();
  double top = 0;
  for (std::size_t k = 0; k < e.size(); ++k) top = std::max(top, e.x[k].z() + e.r[k]);
  return top;
}

double largest_element_diameter(const Scenario& s) { return 2 * dem::largest_element_radius(s); }

ElementData element_data(const Simulation& sim) {
  const auto& sc = sim.scenario();
  const auto& b = sim.bodies();
  const auto& e = sim.elements();
  std::vector<double> r3_sum(sc.shapes.size(), 0.0);
  for (std::size_t k = 0; k < sc.shapes.size(); ++k)
    for (const auto& sp : sc.shapes[k].spheres) r3_sum[k] += sp.radius * sp.radius * sp.radius;
  ElementData d;
  d.spheres.reserve(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    const int body = e.body[k];
    const int shape = b.shape[body];
    const double s = b.scale[body], r = e.r[k] / s;  // as in the shape
    const double share = r * r * r / r3_sum[shape];
    d.spheres.push_back({e.x[k], e.r[k]});
    d.mass.push_back(b.mass[body] * share);
    d.volume.push_back(sc.shapes[shape].volume * s * s * s * share);
  }
  return d;
}

std::vector<Particle> particles_of(const Simulation& sim) {
  const auto& b = sim.bodies();
  std::vector<Particle> out(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    out[i].shape = b.shape[i];
    out[i].material = b.material[i];
    out[i].scale = b.scale[i];
    out[i].position = b.x[i];
    out[i].velocity = b.v[i];
    out[i].angular_velocity = b.omega[i];
    out[i].orientation = b.q[i];
  }
  return out;
}

double rms_speed(const Simulation& sim) {
  const auto& b = sim.bodies();
  if (b.size() == 0) return 0.0;
  double s = 0;
  for (const auto& v : b.v) s += v.squaredNorm();
  return std::sqrt(s / b.size());
}

// ---- heap box and funnel (heap, discharge, vibrate) ----------------------------------
BoxSpec read_box(const ConfigNode& c) {
  c.allow({"width", "depth", "height", "material"});
  BoxSpec b;
  b.width = c.positive("width", b.width);
  b.depth = c.positive("depth", b.depth);
  b.height = c.positive("height", b.height);
  return b;
}

FunnelSpec read_funnel(const ConfigNode& c, const BoxSpec& box) {
  c.allow({"top_diameter", "outlet_diameter", "half_angle", "stem_length", "outlet_height", "material", "segments"});
  FunnelSpec f;
  f.top_diameter = c.positive("top_diameter", f.top_diameter);
  f.outlet_diameter = c.positive("outlet_diameter", f.outlet_diameter);
  f.half_angle_deg = c.positive("half_angle", f.half_angle_deg);
  f.stem_length = c.number("stem_length", f.stem_length);
  f.outlet_height = c.positive("outlet_height", box.height);
  f.segments = static_cast<int>(c.integer("segments", f.segments));
  f.axis = {0.5 * box.width, 0.5 * box.depth};
  if (f.outlet_diameter >= f.top_diameter) c.fail("outlet_diameter", "must be smaller than top_diameter");
  if (f.half_angle_deg >= 89) c.fail("half_angle", "must be below 89 degrees");
  if (f.stem_length < 0) c.fail("stem_length", "must be >= 0");
  if (f.segments < 8) c.fail("segments", "must be >= 8");
  return f;
}

void add_box_walls(Scenario& s, const BoxSpec& b, int material) {
  auto plane = [&](const char* name, Eigen::Vector3d p, Eigen::Vector3d n) {
    Wall w;
    w.kind = Wall::Kind::plane;
    w.name = name;
    w.point = p;
    w.normal = n;
    w.material = material;
    s.walls.push_back(w);
  };
  plane("floor", {0, 0, 0}, {0, 0, 1});
  plane("left", {0, 0, 0}, {1, 0, 0});
  plane("right", {b.width, 0, 0}, {-1, 0, 0});
  auto rect = [&](const char* name, double y) {
    Wall w;
    w.kind = Wall::Kind::mesh;
    w.name = name;
    w.material = material;
    w.mesh = rectangle_mesh({0, y, 0}, {b.width, 0, 0}, {0, 0, b.height});
    s.walls.push_back(w);
  };
  rect("front", 0.0);
  rect("back", b.depth);
}

void add_funnel_wall(Scenario& s, const FunnelSpec& f, int material) {
  Wall w;
  w.kind = Wall::Kind::mesh;
  w.name = "funnel";
  w.material = material;
  w.mesh = funnel_mesh(f);
  s.walls.push_back(w);
}

Eigen::AlignedBox3d funnel_feed_region(const FunnelSpec& f, double feed_height) {
  const double z1 = f.top_z() - 0.05 * f.cone_height(), z0 = z1 - feed_height;
  const double a = 0.7 * f.radius_at(z0) / std::sqrt(2.0);
  return {Eigen::Vector3d(f.axis.x() - a, f.axis.y() - a, z0), Eigen::Vector3d(f.axis.x() + a, f.axis.y() + a, z1)};
}

}  // namespace pb::lab
