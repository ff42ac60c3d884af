// walls: [{plane | rectangle | box | cylinder | mesh (+ units), material, motion, name}].
#include <fmt/format.h>

#include <numbers>

#include "pb/core/mesh_file.hpp"
#include "pb/core/units.hpp"
#include "pb/dem/scenario_reader.hpp"
#include "scenario_sections.hpp"

namespace pb::dem {
namespace {

constexpr double kRpm = 2.0 * std::numbers::pi / 60.0;  // rad/s per rpm

/// rotate: {axis, point, rpm | angular_velocity [rad/s], start} or {axis, point,
/// table: [[time s, rpm], …]} (piecewise linear).
Spin read_spin(const ConfigNode& n) {
  n.allow({"axis", "point", "rpm", "angular_velocity", "start", "table"});
  Spin sp;
  const Eigen::Vector3d axis = n.vec3("axis");
  if (!(axis.norm() > 0) || !axis.allFinite()) n.fail("axis", "must be a non-zero vector");
  sp.axis = axis.normalized();
  sp.pivot = n.vec3("point", Eigen::Vector3d::Zero());
  const int given = n.has("rpm") + n.has("angular_velocity") + n.has("table");
  if (given != 1) n.fail("give exactly one of rpm, angular_velocity [rad/s] or table [[time s, rpm], …]");
  if (n.has("table")) {
    if (n.has("start")) n.fail("start", "a table gives its own times");
    for (const auto& row : n.list("table")) {
      if (!row.is_list() || row.size() != 2) row.fail("each row is [time s, rpm]");
      const auto items = row.items();
      sp.rate.push_back({items[0].as_number(), items[1].as_number() * kRpm});
    }
    if (sp.rate.empty()) n.fail("table", "needs at least one row");  // the order and values: Scenario::check()
  } else {
    sp.rate.push_back({n.number("start", 0.0), n.has("rpm") ? n.number("rpm") * kRpm : n.number("angular_velocity")});
  }
  return sp;
}

Motion read_motion(const ConfigNode& n) {
  n.allow({"type", "velocity", "amplitude", "frequency", "axis", "start", "rotate"});
  Motion m;
  if (n.has("rotate")) m.spin = read_spin(n.need("rotate"));
  if (!n.has("type")) {
    if (!m.spin.active()) n.fail("type", "missing (translate or vibrate; or give rotate:)");
    for (const char* k : {"velocity", "amplitude", "frequency", "axis", "start"})
      if (n.has(k)) n.fail(k, "belongs to a translate or vibrate type (rotate: has its own)");
    return m;
  }
  const auto type = n.text("type");
  m.start = n.number("start", 0.0);
  if (type == "translate") {
    m.kind = Motion::Kind::translate;
    m.velocity = n.vec3("velocity");
  } else if (type == "vibrate") {
    m.kind = Motion::Kind::vibrate;
    m.amplitude = n.number("amplitude");
    m.frequency = n.number("frequency");
    m.axis = n.vec3("axis", Eigen::Vector3d::UnitZ());
  } else {
    n.fail("type", fmt::format("'{}' is not a motion (use translate or vibrate; rotate: is a key of its own)", type));
  }
  return m;
}

}  // namespace

void read_walls(const ConfigNode& root, Scenario& s) {
  for (const auto& n : root.list("walls")) {
    n.allow({"plane", "rectangle", "box", "cylinder", "mesh", "units", "material", "motion", "name"});
    Wall w;
    w.name = n.text("name", n.key());
    w.material = material_ref(n, "material", s);
    const int kinds = n.has("plane") + n.has("rectangle") + n.has("box") + n.has("cylinder") + n.has("mesh");
    if (kinds != 1) n.fail("give exactly one of plane, rectangle, box, cylinder, mesh");
    if (n.has("units") && !n.has("mesh")) n.fail("units", "only applies to mesh walls");
    if (n.has("plane")) {
      const ConfigNode p = n.need("plane");
      p.allow({"point", "normal"});
      w.kind = Wall::Kind::plane;
      w.point = p.vec3("point");
      w.normal = p.vec3("normal");
    } else if (n.has("rectangle")) {
      // A finite plane: corner + two edge vectors, as a two-triangle mesh wall (edges and
      // corners then contact like any mesh feature).
      const ConfigNode r = n.need("rectangle");
      r.allow({"corner", "edge1", "edge2"});
      const Eigen::Vector3d c = r.vec3("corner"), e1 = r.vec3("edge1"), e2 = r.vec3("edge2");
      if (!(e1.cross(e2).norm() > 0)) r.fail("edge1 and edge2 must span a plane");
      w.kind = Wall::Kind::mesh;
      w.mesh = rectangle_mesh(c, e1, e2);
    } else if (n.has("box")) {
      const ConfigNode b = n.need("box");
      b.allow({"min", "max"});
      w.kind = Wall::Kind::box;
      w.min = b.vec3("min");
      w.max = b.vec3("max");
    } else if (n.has("cylinder")) {
      const ConfigNode c = n.need("cylinder");
      c.allow({"point", "axis", "radius"});
      w.kind = Wall::Kind::cylinder;
      w.point = c.vec3("point");
      w.normal = c.vec3("axis");
      w.radius = c.number("radius");
    } else {
      w.kind = Wall::Kind::mesh;
      // STL carries no unit, `shape` and `geometry` default to mm and walls once to m: an mm
      // mesh read as metres is 1000× too big, silently. So a mesh wall names its unit.
      if (!n.has("units"))
        n.fail("units", "missing: give the mesh file's length unit (units: mm, m, um, …; STL files carry none)");
      const double scale = length_unit_to_metres(n.text("units"), n.where("units"));
      w.mesh = read_mesh_file(n.file_path("mesh"), scale, n.where("mesh"));
    }
    if (n.has("motion")) w.motion = read_motion(n.need("motion"));
    s.walls.push_back(std::move(w));
  }
}

}  // namespace pb::dem
