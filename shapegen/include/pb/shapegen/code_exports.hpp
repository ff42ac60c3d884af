#pragma once
/// A clump as other DEM codes take it, ready to run: LIGGGHTS 3.8's
/// `fix particletemplate/multisphere` with the exact mass and inertia (no Monte-Carlo
/// estimate), and a Yade script with `clumpTemplate(relRadii, relPositions)`.
#include <string>
#include <vector>

#include "pb/core/mass_properties.hpp"
#include "pb/core/primes.hpp"
#include "pb/core/sphere.hpp"

namespace pb::shapegen {

/// The spheres about the centre of mass of their union (the mass properties powderbench's DEM
/// uses for a clump shape), with that union's volume and inertia tensor about it (unit density).
struct CentredClump {
  std::vector<Sphere> spheres;  ///< centre of mass at the origin [m]
  MassProperties union_properties;  ///< centroid ~0, inertia [m^5]
};
CentredClump centred_clump(const std::vector<Sphere>& spheres);

/// The LIGGGHTS input lines: one `fix … particletemplate/multisphere` (nspheres, a prime seed,
/// `mass` and `inertia_tensor` for `density` [kg/m^3], `use_density`) reading the spheres
/// from `sphere_file` (one "x y z r" line each, written by the caller from `c.spheres`).
std::string liggghts_template(const CentredClump& c, const std::string& sphere_file, double density,
                              const std::string& source);

/// A Python file for Yade: the spheres, `template = clumpTemplate(relRadii=…, relPositions=…)`
/// and `add_clump(centre)`, which appends one clump to O.bodies.
std::string yade_script(const CentredClump& c, const std::string& source);

}  // namespace pb::shapegen
