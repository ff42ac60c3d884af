#include "pb/dem/materials.hpp"

#include <fmt/format.h>

#include <cmath>

#include "pb/core/error.hpp"

namespace pb::dem {

void MaterialTable::resize_tables(std::size_t old_n) {
  const std::size_t n = materials_.size();
  std::vector<Interaction> interactions(n * n);
  std::vector<PairLaw> laws(n * n);
  std::vector<char> defined(n * n, 0);
  for (std::size_t i = 0; i < old_n; ++i)
    for (std::size_t j = 0; j < old_n; ++j) {
      interactions[i * n + j] = interactions_[i * old_n + j];
      laws[i * n + j] = laws_[i * old_n + j];
      defined[i * n + j] = defined_[i * old_n + j];
    }
  interactions_.swap(interactions);
  laws_.swap(laws);
  defined_.swap(defined);
}

namespace {

void check_material(const Material& m, const std::string& where) {
  auto bad = [&](const char* key, const char* rule) {
    throw Error(fmt::format("{}: material '{}': {} must be {}", where, m.name, key, rule));
  };
  if (!(m.density > 0) || !std::isfinite(m.density)) bad("density", "> 0 (kg/m^3)");
  if (!(m.shear_modulus > 0) || !std::isfinite(m.shear_modulus)) bad("shear_modulus", "> 0 (Pa)");
  if (!(m.poisson > -1 && m.poisson < 0.5)) bad("poisson", "in (-1, 0.5)");
}

}  // namespace

int MaterialTable::add(const Material& m, const std::string& where) {
  for (const auto& e : materials_)
    if (e.name == m.name) throw Error(fmt::format("{}: material '{}' defined twice", where, m.name));
  check_material(m, where);
  const std::size_t old = materials_.size();
  materials_.push_back(m);
  resize_tables(old);
  return static_cast<int>(old);
}

void MaterialTable::set_interaction(int a, int b, const Interaction& in, const std::string& where) {
  const auto pair = fmt::format("{}/{}", materials_[a].name, materials_[b].name);
  auto bad = [&](const char* key, const char* rule) {
    throw Error(fmt::format("{}: pair {}: {} must be {}", where, pair, key, rule));
  };
  if (!(in.restitution > 0 && in.restitution <= 1)) bad("restitution", "in (0, 1]");
  if (!(in.friction >= 0) || !std::isfinite(in.friction)) bad("friction", ">= 0");
  if (!(in.rolling_friction >= 0) || !std::isfinite(in.rolling_friction)) bad("rolling_friction", ">= 0");
  if (!(in.surface_energy >= 0) || !std::isfinite(in.surface_energy)) bad("surface_energy", ">= 0 (J/m^2)");
  const std::size_t n = materials_.size();
  interactions_[a * n + b] = interactions_[b * n + a] = in;
  laws_[a * n + b] = make_pair_law(materials_[a], materials_[b], in);
  laws_[b * n + a] = make_pair_law(materials_[b], materials_[a], in);
  defined_[a * n + b] = defined_[b * n + a] = 1;
}

void MaterialTable::set_material(int i, const Material& m, const std::string& where) {
  Material next = m;
  next.name = materials_[i].name;
  check_material(next, where);
  materials_[i] = next;
  const std::size_t n = materials_.size();
  for (std::size_t j = 0; j < n; ++j) {
    if (!defined_[i * n + j]) continue;
    laws_[i * n + j] = make_pair_law(materials_[i], materials_[j], interactions_[i * n + j]);
    laws_[j * n + i] = make_pair_law(materials_[j], materials_[i], interactions_[i * n + j]);
  }
}

int MaterialTable::index(const std::string& name, const std::string& where) const {
  for (std::size_t i = 0; i < materials_.size(); ++i)
    if (materials_[i].name == name) return static_cast<int>(i);
  throw Error(fmt::format("{}: unknown material '{}'", where, name));
}

void MaterialTable::require_pairs(const std::vector<int>& used, const std::string& where) const {
  for (std::size_t x = 0; x < used.size(); ++x)
    for (std::size_t y = x; y < used.size(); ++y)
      if (!has_pair(used[x], used[y]))
        throw Error(fmt::format("{}: no interaction for the material pair [{}, {}]", where,
                                materials_[used[x]].name, materials_[used[y]].name));
}

}  // namespace pb::dem
