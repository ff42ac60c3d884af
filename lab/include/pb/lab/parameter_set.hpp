#pragma once
/// Named overrides applied to a scenario and a lab test's set-up, by key path:
///   interactions[A,B].friction | .restitution | .rolling_friction | .surface_energy
///       (A or B may be `*`: every defined pair with that material; `interactions[*]`: all)
///   materials.M.density | .shear_modulus | .poisson     (M may be `*`)
///   shapes.S.scale (a number: the shape's size ×) | shapes.S.clump (a clump file)
///   <test>.key.sub … (the lab test's own section, e.g. heap.funnel.outlet_diameter)
/// Unknown paths, pairs that do not exist and impossible values are one-line pb::Errors
/// naming the path.
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "pb/dem/scenario.hpp"

namespace pb::lab {

using ParameterValue = std::variant<double, std::string>;

struct Parameter {
  std::string path;
  ParameterValue value;
};

class ParameterSet {
 public:
  ParameterSet() = default;
  /// Adds (or replaces) an override; the path's syntax is checked here.
  ParameterSet& set(const std::string& path, ParameterValue value);
  ParameterSet& set(const std::string& path, double value) { return set(path, ParameterValue(value)); }
  ParameterSet& set(const std::string& path, const char* file) { return set(path, ParameterValue(std::string(file))); }
  const std::vector<Parameter>& parameters() const { return params_; }
  /// The value set for `path`, if any.
  const ParameterValue* find(const std::string& path) const;
  bool empty() const { return params_.empty(); }

  /// Applies the scenario overrides (interactions, materials, shapes) to `s`.
  void apply(dem::Scenario& s) const;
  /// Applies the overrides of test `kind`'s section to `section` (its JSON); a path naming
  /// another test is an error.
  void apply_section(nlohmann::json& section, const std::string& kind) const;
  /// {path: value, …}
  nlohmann::json to_json() const;

 private:
  std::vector<Parameter> params_;
};

/// `PATH=v1,v2,…` (the CLI's --sweep): the path and its values (numbers where they parse,
/// else text, e.g. clump files). Syntax errors name the argument.
struct Sweep {
  std::string path;
  std::vector<ParameterValue> values;
};
Sweep parse_sweep(const std::string& text);

/// The SI unit of a parameter path's value ("1" for friction, restitution, rolling friction,
/// Poisson's ratio, scale and seed; "J/m^2", "kg/m^3", "Pa"; "m" for the lengths of a test's
/// section, "s" for its times; "" where the path does not say).
std::string parameter_unit(const std::string& path);

/// The grid of several sweeps: every combination, the first sweep varying slowest.
std::vector<ParameterSet> sweep_grid(const std::vector<Sweep>& sweeps, const ParameterSet& base = {});

}  // namespace pb::lab
