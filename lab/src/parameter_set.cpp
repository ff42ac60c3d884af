// Key paths of a ParameterSet and how each is applied (see parameter_set.hpp).
#include "pb/lab/parameter_set.hpp"

#include <fmt/format.h>

#include <regex>

#include "pb/core/error.hpp"
#include "pb/core/parse_numbers.hpp"
#include "lab_common.hpp"
#include "pb/lab/lab_tests.hpp"

namespace pb::lab {
namespace {

const std::regex kInteraction(R"(interactions\[\s*([^,\]\s]+)\s*(?:,\s*([^,\]\s]+)\s*)?\]\.(friction|restitution|rolling_friction|surface_energy))");
const std::regex kMaterial(R"(materials\.([^.]+)\.(density|shear_modulus|poisson))");
const std::regex kShape(R"(shapes\.([^.]+)\.(scale|clump))");

[[noreturn]] void bad(const std::string& path, const std::string& msg) { throw Error(fmt::format("{}: {}", path, msg)); }

double number_of(const Parameter& p) {
  if (const double* v = std::get_if<double>(&p.value)) return *v;
  bad(p.path, fmt::format("must be a number (got '{}')", std::get<std::string>(p.value)));
}

/// TEST.key… with TEST one of the lab tests.
bool is_section_path(const std::string& path) {
  const auto dot = path.find('.');
  if (dot == std::string::npos || path.find('[') != std::string::npos) return false;
  for (const auto& name : lab_test_names())
    if (path.compare(0, dot, name) == 0 && name.size() == dot) return true;
  return false;
}

void apply_interaction(const Parameter& p, const std::smatch& m, dem::Scenario& s) {
  auto& mats = s.materials;
  const std::string a = m[1], b = m[2].matched ? std::string(m[2]) : std::string("*"), field = m[3];
  const double v = number_of(p);
  auto pick = [&](const std::string& name) { return name == "*" ? -1 : mats.index(name, p.path); };
  const int ia = pick(a), ib = pick(b);
  int changed = 0;
  for (int i = 0; i < static_cast<int>(mats.size()); ++i)
    for (int j = i; j < static_cast<int>(mats.size()); ++j) {
      const bool match = ((ia < 0 || ia == i) && (ib < 0 || ib == j)) || ((ia < 0 || ia == j) && (ib < 0 || ib == i));
      if (!match || !mats.has_pair(i, j)) continue;
      dem::Interaction in = mats.interaction(i, j);
      if (field == "friction") in.friction = v;
      else if (field == "restitution") in.restitution = v;
      else if (field == "rolling_friction") in.rolling_friction = v;
      else in.surface_energy = v;
      mats.set_interaction(i, j, in, p.path);
      ++changed;
    }
  if (changed == 0) bad(p.path, fmt::format("no interaction [{}, {}] is defined in the config", a, b));
}

void apply_material(const Parameter& p, const std::smatch& m, dem::Scenario& s) {
  const std::string name = m[1], field = m[2];
  const double v = number_of(p);
  int changed = 0;
  for (int i = 0; i < static_cast<int>(s.materials.size()); ++i) {
    if (name != "*" && s.materials.material(i).name != name) continue;
    dem::Material mat = s.materials.material(i);
    (field == "density" ? mat.density : field == "shear_modulus" ? mat.shear_modulus : mat.poisson) = v;
    s.materials.set_material(i, mat, p.path);
    ++changed;
  }
  if (changed == 0) bad(p.path, fmt::format("unknown material '{}'", name));
}

void apply_shape(const Parameter& p, const std::smatch& m, dem::Scenario& s) {
  const std::string name = m[1], field = m[2];
  const int i = s.shape_index(name);
  if (i < 0) bad(p.path, fmt::format("unknown shape '{}'", name));
  if (field == "scale") {
    const double v = number_of(p);
    if (!(v > 0)) bad(p.path, fmt::format("must be > 0 (got {})", v));
    scale_shape(s.shapes[i], v);
  } else {
    const std::string* file = std::get_if<std::string>(&p.value);
    if (!file) bad(p.path, "give a clump file");
    try {
      s.shapes[i] = dem::clump_shape(name, dem::load_clump_file(*file));
    } catch (const Error& e) {
      bad(p.path, e.what());
    }
  }
}

}  // namespace

ParameterSet& ParameterSet::set(const std::string& path, ParameterValue value) {
  std::smatch m;
  const bool known = std::regex_match(path, m, kInteraction) || std::regex_match(path, m, kMaterial) ||
                     std::regex_match(path, m, kShape) || path == "seed" || is_section_path(path);
  if (!known)
    bad(path, "unknown parameter path (interactions[A,B].friction|restitution|rolling_friction|surface_energy, "
              "materials.M.density|shear_modulus|poisson, shapes.S.scale|clump, seed, or heap|pack|drop|discharge|vibrate.key…)");
  if (path == "seed") {
    const double v = number_of({path, value});
    if (!(v >= 0) || v != std::floor(v)) bad(path, "must be an integer >= 0");
  }
  for (auto& p : params_)
    if (p.path == path) {
      p.value = std::move(value);
      return *this;
    }
  params_.push_back({path, std::move(value)});
  return *this;
}

const ParameterValue* ParameterSet::find(const std::string& path) const {
  for (const auto& p : params_)
    if (p.path == path) return &p.value;
  return nullptr;
}

void ParameterSet::apply(dem::Scenario& s) const {
  for (const auto& p : params_) {
    std::smatch m;
    if (std::regex_match(p.path, m, kInteraction)) apply_interaction(p, m, s);
    else if (std::regex_match(p.path, m, kMaterial)) apply_material(p, m, s);
    else if (std::regex_match(p.path, m, kShape)) apply_shape(p, m, s);
    else if (p.path == "seed") s.seed = static_cast<unsigned long>(number_of(p));
  }
}

void ParameterSet::apply_section(nlohmann::json& section, const std::string& kind) const {
  for (const auto& p : params_) {
    std::smatch m;
    if (!is_section_path(p.path)) continue;
    const auto dot = p.path.find('.');
    if (p.path.substr(0, dot) != kind)
      bad(p.path, fmt::format("names the '{}' test's section, but this is a {} config", p.path.substr(0, dot), kind));
    nlohmann::json* node = &section;
    std::size_t start = dot + 1;
    for (;;) {
      const auto next = p.path.find('.', start);
      const std::string key = p.path.substr(start, next == std::string::npos ? std::string::npos : next - start);
      if (key.empty()) bad(p.path, "empty key");
      if (!node->is_object()) bad(p.path, fmt::format("'{}' is not inside a mapping", key));
      if (next == std::string::npos) {
        (*node)[key] = std::visit([](const auto& v) { return nlohmann::json(v); }, p.value);
        break;
      }
      if (!node->contains(key)) (*node)[key] = nlohmann::json::object();
      node = &(*node)[key];
      start = next + 1;
    }
  }
}

nlohmann::json ParameterSet::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& p : params_) j[p.path] = std::visit([](const auto& v) { return nlohmann::json(v); }, p.value);
  return j;
}

Sweep parse_sweep(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw Error(fmt::format("--sweep: '{}' is not PATH=v1,v2,… (e.g. 'interactions[TAED,*].friction=0.3,0.5')", text));
  Sweep s;
  s.path = text.substr(0, eq);
  for (std::size_t start = eq + 1;;) {
    const auto comma = text.find(',', start);
    const std::string v = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (v.empty()) throw Error(fmt::format("--sweep: '{}': an empty value", text));
    if (const auto x = parse_finite(v)) s.values.emplace_back(*x);
    else s.values.emplace_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  ParameterSet check;
  check.set(s.path, s.values.front());  // the path's syntax, before any run
  return s;
}

std::vector<ParameterSet> sweep_grid(const std::vector<Sweep>& sweeps, const ParameterSet& base) {
  std::vector<ParameterSet> grid = {base};
  for (const auto& sw : sweeps) {
    std::vector<ParameterSet> next;
    for (const auto& g : grid)
      for (const auto& v : sw.values) next.push_back(ParameterSet(g).set(sw.path, v));
    grid = std::move(next);
  }
  return grid;
}

std::string parameter_unit(const std::string& path) {
  const std::string leaf = path.substr(path.find_last_of('.') + 1);
  static const std::pair<const char*, const char*> units[] = {
      {"friction", "1"}, {"restitution", "1"}, {"rolling_friction", "1"}, {"poisson", "1"}, {"scale", "1"},
      {"seed", "1"}, {"surface_energy", "J/m^2"}, {"density", "kg/m^3"}, {"shear_modulus", "Pa"},
      {"max_time", "s"}, {"fill_time", "s"}, {"duration", "s"}, {"check_every", "s"}, {"frequency", "Hz"},
      {"mass_rate", "kg/s"}, {"total_mass", "kg"}, {"half_angle_deg", "deg"}};
  for (const auto& [name, unit] : units)
    if (leaf == name) return unit;
  static const char* lengths[] = {"diameter", "width", "depth", "height", "length", "amplitude", "radius"};
  for (const char* l : lengths)
    if (leaf.find(l) != std::string::npos) return "m";
  return "";
}

}  // namespace pb::lab
