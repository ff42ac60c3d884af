// Measured surface energies to the simulation's moduli at constant Cohesion number (eq. 5.1).
#include <fmt/format.h>

#include "pb/calibrate/calibration.hpp"
#include "pb/calibrate/cohesion.hpp"

namespace pb::calibrate {

void check_measured_moduli(const Experiment& x, const dem::Scenario& s) {
  for (const auto& [name, E] : x.measured_youngs) s.materials.index(name, "measured_youngs_modulus." + name);
}

lab::ParameterSet simulation_parameters(const Experiment& x, const dem::Scenario& s, const lab::ParameterSet& p) {
  if (x.measured_youngs.empty()) return p;
  dem::Scenario run = s;
  p.apply(run);  // the run's materials and (measured) surface energies
  const dem::MaterialTable& mt = run.materials;
  auto measured = [&](int i) {
    const auto it = x.measured_youngs.find(mt.material(i).name);
    return it == x.measured_youngs.end() ? mt.material(i).youngs_modulus() : it->second;
  };
  // The surface energies are set pair by pair below, so the overrides that set them go.
  lab::ParameterSet q;
  const std::string suffix = ".surface_energy";
  for (const auto& par : p.parameters())
    if (!par.path.ends_with(suffix)) q.set(par.path, par.value);
  for (int a = 0; a < static_cast<int>(mt.size()); ++a)
    for (int b = a; b < static_cast<int>(mt.size()); ++b) {
      if (!mt.has_pair(a, b) || !(mt.interaction(a, b).surface_energy > 0)) continue;
      const dem::Material &A = mt.material(a), &B = mt.material(b);
      const double E_sim = effective_modulus(A.youngs_modulus(), A.poisson, B.youngs_modulus(), B.poisson);
      const double E_exp = effective_modulus(measured(a), A.poisson, measured(b), B.poisson);
      q.set(fmt::format("interactions[{},{}]{}", A.name, B.name, suffix),
            scale_gamma_to_modulus(mt.interaction(a, b).surface_energy, E_exp, E_sim));  // eq. 5.1
    }
  return q;
}

}  // namespace pb::calibrate
