#pragma once
/// A material and a material pair's interaction parameters (EDEM's "material" and
/// "interaction" tables). SI units.
#include <string>

namespace pb::dem {

struct Material {
  std::string name;
  double density = 0.0;        ///< kg/m³
  double shear_modulus = 0.0;  ///< G [Pa]
  double poisson = 0.0;        ///< ν
  double youngs_modulus() const { return 2.0 * shear_modulus * (1.0 + poisson); }
};

struct Interaction {
  double restitution = 0.5;       ///< e in (0, 1]
  double friction = 0.5;          ///< sliding μ >= 0
  double rolling_friction = 0.0;  ///< μ_r >= 0
  double surface_energy = 0.0;    ///< γ [J/m²] >= 0 (JKR when > 0)
};

}  // namespace pb::dem
