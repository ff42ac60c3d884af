#include "pb/shapegen/code_exports.hpp"

#include <fmt/format.h>

namespace pb::shapegen {

CentredClump centred_clump(const std::vector<Sphere>& spheres) {
  CentredClump c;
  // The same quadrature as the DEM's clump shapes (dem/src/scenario.cpp, clump_shape).
  const MassProperties mp = sphere_union_mass_properties(spheres, 64);
  for (const auto& s : spheres) c.spheres.push_back({s.centre - mp.centroid, s.radius});
  c.union_properties = sphere_union_mass_properties(c.spheres, 64);
  return c;
}

std::string liggghts_template(const CentredClump& c, const std::string& sphere_file, double density,
                              const std::string& source) {
  const double mass = density * c.union_properties.volume;
  const Eigen::Matrix3d I = density * c.union_properties.inertia;
  return fmt::format(
      "# powderbench clump of {} spheres from {}, for LIGGGHTS 3.8 (SI units).\n"
      "# Sphere positions in {} are about the clump's centre of mass; mass and inertia below are\n"
      "# the sphere union's for density {} kg/m^3 (as powderbench's DEM uses them), so LIGGGHTS\n"
      "# needs no Monte-Carlo estimate. For another density, rerun `powderbench shape --density`.\n"
      "# Give each template its own prime seed and consecutive type (1, 2, ...).\n"
      "fix pts1 all particletemplate/multisphere {} atom_type 1 density constant {} nspheres {} ntry 1000000 "
      "spheres file {} scale 1.0 type 1 mass {:.9g} inertia_tensor {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} use_density\n",
      c.spheres.size(), source, sphere_file, density, next_prime(15485862), density, c.spheres.size(), sphere_file, mass,
      I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2));
}

std::string yade_script(const CentredClump& c, const std::string& source) {
  std::string radii, positions;
  for (const auto& s : c.spheres) {
    radii += fmt::format("{}{:.9g}", radii.empty() ? "" : ", ", s.radius);
    positions += fmt::format("{}({:.9g}, {:.9g}, {:.9g})", positions.empty() ? "" : ",\n                ", s.centre.x(),
                             s.centre.y(), s.centre.z());
  }
  return fmt::format(
      "# powderbench clump of {} spheres from {}, for Yade (SI units: metres).\n"
      "# Positions about the clump's centre of mass. In a Yade script:\n"
      "#   exec(open('this_file.py').read())\n"
      "#   add_clump((0, 0, 0.01))                                   # one clump\n"
      "#   O.bodies.replaceByClumps([template], [1.0])               # or turn spheres into clumps\n"
      "from yade import utils\n"
      "\n"
      "relRadii = [{}]\n"
      "relPositions = [{}]\n"
      "template = utils.clumpTemplate(relRadii=relRadii, relPositions=relPositions)\n"
      "\n"
      "\n"
      "def add_clump(centre, **sphere_args):\n"
      "    \"\"\"Appends one clump with its centre of mass at `centre` (metres); returns its id.\"\"\"\n"
      "    members = [utils.sphere((centre[0] + p[0], centre[1] + p[1], centre[2] + p[2]), r, **sphere_args)\n"
      "               for p, r in zip(relPositions, relRadii)]\n"
      "    return O.bodies.appendClumped(members, discretization=20)[0]  # mass and inertia of the union\n",
      c.spheres.size(), source, radii, positions);
}

}  // namespace pb::shapegen
