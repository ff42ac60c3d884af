// materials: {NAME: {density, shear_modulus, poisson}}; interactions: [{pair: [A, B],
// restitution, friction, rolling_friction, surface_energy}].
#include <fmt/format.h>

#include "scenario_sections.hpp"

namespace pb::dem {

void read_materials(const ConfigNode& root, Scenario& s) {
  const ConfigNode mats = root.need("materials");
  if (!mats.is_map() || mats.size() == 0) mats.fail("must map names to {density, shear_modulus, poisson}");
  for (const auto& [name, m] : mats.entries()) {
    m.allow({"density", "shear_modulus", "poisson"});
    s.materials.add({name, m.number("density"), m.number("shear_modulus"), m.number("poisson")}, m.where());
  }
  for (const auto& n : root.list("interactions")) {
    n.allow({"pair", "restitution", "friction", "rolling_friction", "surface_energy"});
    const ConfigNode pair = n.need("pair");
    if (!pair.is_list() || pair.size() != 2) pair.fail("must be [A, B]");
    const auto names = pair.items();
    const int a = s.materials.index(names[0].as_text(), pair.where());
    const int b = s.materials.index(names[1].as_text(), pair.where());
    Interaction in;
    in.restitution = n.number("restitution");
    in.friction = n.number("friction");
    in.rolling_friction = n.number("rolling_friction", 0.0);
    in.surface_energy = n.number("surface_energy", 0.0);
    s.materials.set_interaction(a, b, in, n.where());
  }
}

}  // namespace pb::dem
