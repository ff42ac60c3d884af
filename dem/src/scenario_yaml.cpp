// yaml-cpp reader for scenarios (JSON is YAML, so .json files load too). Every key is
// checked: unknown keys, wrong types and bad values are errors naming file and key path.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "pb/core/error.hpp"
#include "pb/core/mesh_file.hpp"
#include "pb/core/units.hpp"
#include "pb/dem/scenario.hpp"

namespace pb::dem {
namespace {

struct Reader {
  std::string file;
  std::filesystem::path dir;

  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    throw Error(fmt::format("{}: {}: {}", file, key, msg));
  }
  void allow(const YAML::Node& n, const std::string& key, std::initializer_list<const char*> keys) const {
    if (!n.IsMap()) fail(key, "must be a mapping");
    const std::set<std::string> ok(keys.begin(), keys.end());
    for (const auto& kv : n) {
      const auto k = kv.first.as<std::string>();
      if (!ok.count(k)) {
        std::string list;
        for (const auto& a : ok) list += (list.empty() ? "" : ", ") + a;
        fail(key.empty() ? k : key + "." + k, fmt::format("unknown key (allowed here: {})", list));
      }
    }
  }
  double number(const YAML::Node& n, const std::string& key) const {
    if (!n || !n.IsScalar()) fail(key, "must be a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, fmt::format("must be a number (got '{}')", n.Scalar()));
    }
    if (!std::isfinite(v)) fail(key, "must be finite (got NaN/inf)");
    return v;
  }
  double number_or(const YAML::Node& parent, const char* k, const std::string& key, double def) const {
    return parent[k] ? number(parent[k], key + "." + k) : def;
  }
  long integer(const YAML::Node& n, const std::string& key) const {
    const double v = number(n, key);
    if (v != std::floor(v)) fail(key, "must be an integer");
    return static_cast<long>(v);
  }
  bool boolean(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "must be true or false");
    }
  }
  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n || !n.IsScalar()) fail(key, "must be a string");
    return n.as<std::string>();
  }
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key) const {
    if (!n || !n.IsSequence() || n.size() != 3) fail(key, "must be a list of 3 numbers [x, y, z]");
    return {number(n[0], key + "[0]"), number(n[1], key + "[1]"), number(n[2], key + "[2]")};
  }
  Eigen::Vector3d vec3_or(const YAML::Node& parent, const char* k, const std::string& key, const Eigen::Vector3d& def) const {
    return parent[k] ? vec3(parent[k], key + "." + k) : def;
  }
  YAML::Node need(const YAML::Node& parent, const char* k, const std::string& key) const {
    if (!parent[k]) fail(key.empty() ? k : key + "." + k, "is required");
    return parent[k];
  }
  std::filesystem::path path_of(const std::string& p) const {
    const std::filesystem::path q(p);
    return q.is_absolute() ? q : dir / q;
  }
};

std::vector<Sphere> sphere_list(const Reader& r, const YAML::Node& n, const std::string& key) {
  if (!n.IsSequence() || n.size() == 0) r.fail(key, "must be a non-empty list of [x, y, z, r]");
  std::vector<Sphere> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const auto k = fmt::format("{}[{}]", key, i);
    if (!n[i].IsSequence() || n[i].size() != 4) r.fail(k, "must be [x, y, z, r]");
    Sphere s{{r.number(n[i][0], k), r.number(n[i][1], k), r.number(n[i][2], k)}, r.number(n[i][3], k)};
    if (!(s.radius > 0)) r.fail(k, "radius must be > 0");
    out.push_back(s);
  }
  return out;
}

std::vector<Sphere> clump_file_spheres(const Reader& r, const std::filesystem::path& path_in, const std::string& key) {
  // "sweep.json#N": the N-sphere row of a `shape --sweep` output.
  std::filesystem::path p = path_in;
  long row = 0;
  const std::string text = path_in.string();
  if (const auto hash = text.rfind('#'); hash != std::string::npos) {
    p = text.substr(0, hash);
    try {
      std::size_t used = 0;
      row = std::stol(text.substr(hash + 1), &used);
      if (used != text.size() - hash - 1 || row < 1) throw std::invalid_argument(text);
    } catch (const std::exception&) {
      r.fail(key, fmt::format("'{}': after '#' give the number of spheres of a `shape --sweep` row", text));
    }
  }
  YAML::Node j;
  try {
    j = YAML::LoadFile(p.string());
  } catch (const YAML::BadFile&) {
    r.fail(key, fmt::format("cannot read clump file '{}'", p.string()));
  } catch (const YAML::Exception& e) {
    r.fail(key, fmt::format("clump file '{}' is not valid JSON: {}", p.string(), e.what()));
  }
  Reader inner{p.string(), p.parent_path()};
  if (row > 0) {
    if (!j["sweep"] || !j["sweep"].IsSequence()) r.fail(key, fmt::format("'{}' is not a `shape --sweep` output", p.string()));
    for (const auto& e : j["sweep"])
      if (e["n_spheres"] && e["n_spheres"].as<long>() == row && e["spheres"]) return sphere_list(inner, e["spheres"], "spheres");
    r.fail(key, fmt::format("'{}' has no {}-sphere row", p.string(), row));
  }
  if (!j["spheres"]) r.fail(key, fmt::format("clump file '{}' has no 'spheres'", p.string()));
  return sphere_list(inner, j["spheres"], "spheres");
}

Motion motion(const Reader& r, const YAML::Node& n, const std::string& key) {
  r.allow(n, key, {"type", "velocity", "amplitude", "frequency", "axis", "start"});
  Motion m;
  const auto type = r.text(r.need(n, "type", key), key + ".type");
  m.start = r.number_or(n, "start", key, 0.0);
  if (type == "translate") {
    m.kind = Motion::Kind::translate;
    m.velocity = r.vec3(r.need(n, "velocity", key), key + ".velocity");
  } else if (type == "vibrate") {
    m.kind = Motion::Kind::vibrate;
    m.amplitude = r.number(r.need(n, "amplitude", key), key + ".amplitude");
    m.frequency = r.number(r.need(n, "frequency", key), key + ".frequency");
    m.axis = r.vec3_or(n, "axis", key, Eigen::Vector3d::UnitZ());
  } else {
    r.fail(key + ".type", fmt::format("'{}' is not a motion (use translate or vibrate)", type));
  }
  return m;
}

Eigen::Quaterniond quaternion(const Reader& r, const YAML::Node& n, const std::string& key) {
  if (!n.IsSequence() || n.size() != 4) r.fail(key, "must be a quaternion [w, x, y, z]");
  Eigen::Quaterniond q(r.number(n[0], key), r.number(n[1], key), r.number(n[2], key), r.number(n[3], key));
  if (!(q.norm() > 0)) r.fail(key, "must be non-zero");
  return q.normalized();
}

int shape_index(const Reader& r, const Scenario& s, const YAML::Node& n, const std::string& key) {
  const auto name = r.text(n, key);
  for (std::size_t i = 0; i < s.shapes.size(); ++i)
    if (s.shapes[i].name == name) return static_cast<int>(i);
  r.fail(key, fmt::format("unknown shape '{}'", name));
}

YAML::Node read_yaml_file(const std::filesystem::path& path) {
  try {
    return YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw Error(fmt::format("{}: cannot read the scenario file", path.string()));
  } catch (const YAML::ParserException& e) {
    throw Error(fmt::format("{}: line {}: {}", path.string(), e.mark.line + 1, e.msg));
  }
}

/// Makes the file paths of an included file's shapes (clump) and walls (mesh) absolute,
/// so they resolve from the included file's folder.
void absolutise_paths(YAML::Node root, const std::filesystem::path& dir) {
  auto fix = [&](YAML::Node n, const char* key) {
    if (n.IsMap() && n[key] && n[key].IsScalar()) {
      const std::filesystem::path p(n[key].as<std::string>());
      if (p.is_relative()) n[key] = std::filesystem::absolute(dir / p).lexically_normal().string();
    }
  };
  if (root["shapes"] && root["shapes"].IsMap())
    for (auto kv : root["shapes"]) fix(kv.second, "clump");
  if (root["walls"] && root["walls"].IsSequence())
    for (auto w : root["walls"]) fix(w, "mesh");
}

/// Reads `path`, merging `include: other.yaml` (recursively, up to 8 deep): the included
/// file's materials and shapes are added unless redefined here, its interactions come
/// first (so pairs given here win), and any other key is used when absent here.
YAML::Node load_with_includes(const std::filesystem::path& path, int depth) {
  YAML::Node root = read_yaml_file(path);
  if (!root.IsMap() || !root["include"]) return root;
  if (depth >= 8) throw Error(fmt::format("{}: include: nested more than 8 deep (a cycle?)", path.string()));
  if (!root["include"].IsScalar()) throw Error(fmt::format("{}: include: must be a file name", path.string()));
  std::filesystem::path inc(root["include"].as<std::string>());
  if (inc.is_relative()) inc = path.parent_path() / inc;
  YAML::Node base = load_with_includes(inc, depth + 1);
  if (!base.IsMap()) throw Error(fmt::format("{}: must be a mapping of keys (included from {})", inc.string(), path.string()));
  absolutise_paths(base, inc.parent_path());
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : base) {
    const auto k = kv.first.as<std::string>();
    if ((k == "materials" || k == "shapes") && root[k] && root[k].IsMap() && kv.second.IsMap()) {
      YAML::Node merged(YAML::NodeType::Map);
      for (const auto& e : kv.second)
        if (!root[k][e.first.as<std::string>()]) merged[e.first] = e.second;
      for (const auto& e : root[k]) merged[e.first] = e.second;
      out[k] = merged;
    } else if (k == "interactions" && root[k] && root[k].IsSequence() && kv.second.IsSequence()) {
      YAML::Node list(YAML::NodeType::Sequence);
      for (const auto& e : kv.second) list.push_back(e);
      for (const auto& e : root[k]) list.push_back(e);
      out[k] = list;
    } else {
      out[k] = root[k] ? root[k] : kv.second;
    }
  }
  for (const auto& kv : root) {
    const auto k = kv.first.as<std::string>();
    if (k != "include" && !out[k]) out[k] = kv.second;
  }
  return out;
}

/// YAML → JSON (numbers, booleans and null recognised in plain scalars).
nlohmann::json to_json(const YAML::Node& n) {
  if (n.IsMap()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& kv : n) j[kv.first.as<std::string>()] = to_json(kv.second);
    return j;
  }
  if (n.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& e : n) j.push_back(to_json(e));
    return j;
  }
  if (!n.IsScalar() || n.IsNull()) return nullptr;
  const std::string& text = n.Scalar();
  if (n.Tag() != "!") {  // plain (unquoted) scalar
    if (text == "true" || text == "True") return true;
    if (text == "false" || text == "False") return false;
    try {
      std::size_t used = 0;
      const double v = std::stod(text, &used);
      if (used == text.size()) return v;
    } catch (const std::exception&) {
    }
  }
  return text;
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& path) { return load_scenario(path, "", nullptr); }

std::vector<Sphere> load_clump_file(const std::filesystem::path& path) {
  Reader r{path.string(), path.parent_path()};
  return clump_file_spheres(r, path, "clump");
}

Scenario load_scenario(const std::filesystem::path& path, const std::string& section, std::string* section_json) {
  Reader r{path.string(), path.parent_path()};
  YAML::Node root = load_with_includes(path, 0);
  Scenario s;
  s.source = path;
  if (!root.IsMap()) r.fail("(top level)", "must be a mapping of keys");
  r.allow(root, "", {"seed", "gravity", "time_step", "duration", "materials", "interactions", "shapes",
                     "particles", "factories", "walls", "output", "domain", "max_overlap",
                     section.empty() ? "duration" : section.c_str()});
  if (section_json) *section_json = root[section] ? to_json(root[section]).dump() : std::string("{}");
  if (root["seed"]) s.seed = static_cast<unsigned long>(r.integer(root["seed"], "seed"));
  s.gravity = r.vec3_or(root, "gravity", "", s.gravity);
  const auto ts = section.empty() || root["time_step"] ? r.need(root, "time_step", "") : YAML::Load("{rayleigh_fraction: 0.2}");
  if (ts.IsMap()) {
    r.allow(ts, "time_step", {"rayleigh_fraction"});
    s.rayleigh_fraction = r.number(r.need(ts, "rayleigh_fraction", "time_step"), "time_step.rayleigh_fraction");
  } else {
    s.time_step = r.number(ts, "time_step");
  }
  s.duration = section.empty() || root["duration"] ? r.number(r.need(root, "duration", ""), "duration") : 1e9;
  if (root["max_overlap"]) s.max_overlap = r.number(root["max_overlap"], "max_overlap");

  const auto mats = r.need(root, "materials", "");
  if (!mats.IsMap() || mats.size() == 0) r.fail("materials", "must map names to {density, shear_modulus, poisson}");
  for (const auto& kv : mats) {
    const auto name = kv.first.as<std::string>();
    const auto key = "materials." + name;
    r.allow(kv.second, key, {"density", "shear_modulus", "poisson"});
    Material m{name, r.number(r.need(kv.second, "density", key), key + ".density"),
               r.number(r.need(kv.second, "shear_modulus", key), key + ".shear_modulus"),
               r.number(r.need(kv.second, "poisson", key), key + ".poisson")};
    s.materials.add(m, r.file + ": " + key);
  }
  if (root["interactions"]) {
    const auto& list = root["interactions"];
    if (!list.IsSequence()) r.fail("interactions", "must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const auto key = fmt::format("interactions[{}]", i);
      const auto& n = list[i];
      r.allow(n, key, {"pair", "restitution", "friction", "rolling_friction", "surface_energy"});
      const auto pair = r.need(n, "pair", key);
      if (!pair.IsSequence() || pair.size() != 2) r.fail(key + ".pair", "must be [A, B]");
      const int a = s.materials.index(r.text(pair[0], key + ".pair[0]"), r.file + ": " + key + ".pair");
      const int b = s.materials.index(r.text(pair[1], key + ".pair[1]"), r.file + ": " + key + ".pair");
      Interaction in;
      in.restitution = r.number(r.need(n, "restitution", key), key + ".restitution");
      in.friction = r.number(r.need(n, "friction", key), key + ".friction");
      in.rolling_friction = r.number_or(n, "rolling_friction", key, 0.0);
      in.surface_energy = r.number_or(n, "surface_energy", key, 0.0);
      s.materials.set_interaction(a, b, in, r.file + ": " + key);
    }
  }
  const auto shapes = r.need(root, "shapes", "");
  if (!shapes.IsMap()) r.fail("shapes", "must map names to {sphere: r} | {clump: file.json} | {spheres: [...]}");
  for (const auto& kv : shapes) {
    const auto name = kv.first.as<std::string>();
    const auto key = "shapes." + name;
    r.allow(kv.second, key, {"sphere", "clump", "spheres"});
    if (kv.second.size() != 1) r.fail(key, "give exactly one of sphere, clump, spheres");
    if (kv.second["sphere"]) {
      const double rad = r.number(kv.second["sphere"], key + ".sphere");
      if (!(rad > 0)) r.fail(key + ".sphere", "radius must be > 0");
      s.shapes.push_back(sphere_shape(name, rad));
    } else if (kv.second["clump"]) {
      s.shapes.push_back(clump_shape(name, clump_file_spheres(r, r.path_of(r.text(kv.second["clump"], key + ".clump")), key + ".clump")));
    } else {
      s.shapes.push_back(clump_shape(name, sphere_list(r, kv.second["spheres"], key + ".spheres")));
    }
  }
  if (root["particles"]) {
    const auto& list = root["particles"];
    if (!list.IsSequence()) r.fail("particles", "must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const auto key = fmt::format("particles[{}]", i);
      const auto& n = list[i];
      r.allow(n, key, {"shape", "material", "position", "velocity", "angular_velocity", "orientation"});
      Particle p;
      p.shape = shape_index(r, s, r.need(n, "shape", key), key + ".shape");
      p.material = s.materials.index(r.text(r.need(n, "material", key), key + ".material"), r.file + ": " + key + ".material");
      p.position = r.vec3(r.need(n, "position", key), key + ".position");
      p.velocity = r.vec3_or(n, "velocity", key, p.velocity);
      p.angular_velocity = r.vec3_or(n, "angular_velocity", key, p.angular_velocity);
      if (n["orientation"]) p.orientation = quaternion(r, n["orientation"], key + ".orientation");
      s.particles.push_back(p);
    }
  }
  if (root["factories"]) {
    const auto& list = root["factories"];
    if (!list.IsSequence()) r.fail("factories", "must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const auto key = fmt::format("factories[{}]", i);
      const auto& n = list[i];
      r.allow(n, key, {"shape", "material", "count", "mass_rate", "total_mass", "region", "velocity", "start"});
      Factory f;
      f.shape = shape_index(r, s, r.need(n, "shape", key), key + ".shape");
      f.material = s.materials.index(r.text(r.need(n, "material", key), key + ".material"), r.file + ": " + key + ".material");
      if (n["count"]) {
        if (n["mass_rate"] || n["total_mass"]) r.fail(key, "give count, or mass_rate with total_mass, not both");
        f.count = r.integer(n["count"], key + ".count");
        if (f.count <= 0) r.fail(key + ".count", "must be > 0");
      } else {
        f.mass_rate = r.number(r.need(n, "mass_rate", key), key + ".mass_rate");
        f.total_mass = r.number(r.need(n, "total_mass", key), key + ".total_mass");
      }
      const auto region = r.need(n, "region", key);
      r.allow(region, key + ".region", {"box"});
      const auto box = r.need(region, "box", key + ".region");
      r.allow(box, key + ".region.box", {"min", "max"});
      f.region_min = r.vec3(r.need(box, "min", key + ".region.box"), key + ".region.box.min");
      f.region_max = r.vec3(r.need(box, "max", key + ".region.box"), key + ".region.box.max");
      f.velocity = r.vec3_or(n, "velocity", key, f.velocity);
      f.start = r.number_or(n, "start", key, 0.0);
      s.factories.push_back(f);
    }
  }
  if (root["walls"]) {
    const auto& list = root["walls"];
    if (!list.IsSequence()) r.fail("walls", "must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const auto key = fmt::format("walls[{}]", i);
      const auto& n = list[i];
      r.allow(n, key, {"plane", "rectangle", "box", "cylinder", "mesh", "units", "material", "motion", "name"});
      Wall w;
      w.name = n["name"] ? r.text(n["name"], key + ".name") : key;
      w.material = s.materials.index(r.text(r.need(n, "material", key), key + ".material"), r.file + ": " + key + ".material");
      const int kinds = (n["plane"] ? 1 : 0) + (n["rectangle"] ? 1 : 0) + (n["box"] ? 1 : 0) + (n["cylinder"] ? 1 : 0) +
                        (n["mesh"] ? 1 : 0);
      if (kinds != 1) r.fail(key, "give exactly one of plane, rectangle, box, cylinder, mesh");
      if (n["units"] && !n["mesh"]) r.fail(key + ".units", "only applies to mesh walls");
      if (n["plane"]) {
        w.kind = Wall::Kind::plane;
        r.allow(n["plane"], key + ".plane", {"point", "normal"});
        w.point = r.vec3(r.need(n["plane"], "point", key + ".plane"), key + ".plane.point");
        w.normal = r.vec3(r.need(n["plane"], "normal", key + ".plane"), key + ".plane.normal");
      } else if (n["rectangle"]) {
        // A finite plane: corner + two edge vectors, as a two-triangle mesh wall (edges and
        // corners then contact like any mesh feature).
        r.allow(n["rectangle"], key + ".rectangle", {"corner", "edge1", "edge2"});
        const Eigen::Vector3d c = r.vec3(r.need(n["rectangle"], "corner", key + ".rectangle"), key + ".rectangle.corner");
        const Eigen::Vector3d e1 = r.vec3(r.need(n["rectangle"], "edge1", key + ".rectangle"), key + ".rectangle.edge1");
        const Eigen::Vector3d e2 = r.vec3(r.need(n["rectangle"], "edge2", key + ".rectangle"), key + ".rectangle.edge2");
        if (!(e1.cross(e2).norm() > 0)) r.fail(key + ".rectangle", "edge1 and edge2 must span a plane");
        w.kind = Wall::Kind::mesh;
        w.mesh = rectangle_mesh(c, e1, e2);
      } else if (n["box"]) {
        w.kind = Wall::Kind::box;
        r.allow(n["box"], key + ".box", {"min", "max"});
        w.min = r.vec3(r.need(n["box"], "min", key + ".box"), key + ".box.min");
        w.max = r.vec3(r.need(n["box"], "max", key + ".box"), key + ".box.max");
      } else if (n["cylinder"]) {
        w.kind = Wall::Kind::cylinder;
        r.allow(n["cylinder"], key + ".cylinder", {"point", "axis", "radius"});
        w.point = r.vec3(r.need(n["cylinder"], "point", key + ".cylinder"), key + ".cylinder.point");
        w.normal = r.vec3(r.need(n["cylinder"], "axis", key + ".cylinder"), key + ".cylinder.axis");
        w.radius = r.number(r.need(n["cylinder"], "radius", key + ".cylinder"), key + ".cylinder.radius");
      } else {
        w.kind = Wall::Kind::mesh;
        const std::string unit = n["units"] ? r.text(n["units"], key + ".units") : "m";
        const double scale = length_unit_to_metres(unit, r.file + ": " + key + ".units");
        w.mesh = read_mesh_file(r.path_of(r.text(n["mesh"], key + ".mesh")), scale, r.file + ": " + key + ".mesh");
      }
      if (n["motion"]) w.motion = motion(r, n["motion"], key + ".motion");
      s.walls.push_back(std::move(w));
    }
  }
  if (root["output"]) {
    const auto& o = root["output"];
    r.allow(o, "output", {"every", "vtk", "csv", "checkpoint_every", "progress_every"});
    s.output.every = r.number_or(o, "every", "output", 0.0);
    if (o["vtk"]) s.output.vtk = r.boolean(o["vtk"], "output.vtk");
    if (o["csv"]) s.output.csv = r.boolean(o["csv"], "output.csv");
    s.output.checkpoint_every = r.number_or(o, "checkpoint_every", "output", 0.0);
    s.output.progress_every = r.number_or(o, "progress_every", "output", 2.0);
    if (s.output.every < 0 || s.output.checkpoint_every < 0) r.fail("output", "intervals must be >= 0");
  }
  if (root["domain"]) {
    r.allow(root["domain"], "domain", {"min", "max"});
    const Eigen::Vector3d lo = r.vec3(r.need(root["domain"], "min", "domain"), "domain.min");
    const Eigen::Vector3d hi = r.vec3(r.need(root["domain"], "max", "domain"), "domain.max");
    if (!(hi.array() > lo.array()).all()) r.fail("domain", "max must exceed min on every axis");
    s.domain = Eigen::AlignedBox3d(lo, hi);
  }
  s.check();
  return s;
}

}  // namespace pb::dem
