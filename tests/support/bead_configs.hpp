#pragma once
// Config text shared by the lab and calibration tests: 2 mm glass beads and a Perspex box.
#include <string>

namespace pb::test {

inline const std::string kBeads2mm =
    "materials:\n"
    "  glass: {density: 2500, shear_modulus: 1.0e7, poisson: 0.25}\n"
    "  perspex: {density: 1190, shear_modulus: 1.0e8, poisson: 0.25}\n"
    "interactions:\n"
    "  - {pair: [glass, glass], restitution: 0.5, friction: 0.5, rolling_friction: 0.1}\n"
    "  - {pair: [glass, perspex], restitution: 0.5, friction: 0.3, rolling_friction: 0.1}\n"
    "shapes:\n"
    "  bead: {sphere: 1.0e-3}\n";

}  // namespace pb::test
