#pragma once
// Config text shared by the lab and calibration tests: 2 mm glass beads and a Perspex box
// (tests/support/beads_2mm.yaml, which the calibrate shell tests use too).
#include <string>

#include "support/temp_dir.hpp"

namespace pb::test {

inline const std::string kBeads2mm = read_text(std::string(PB_SOURCE_DIR) + "/tests/support/beads_2mm.yaml");

/// Two materials of identical 2 mm beads, glass and blue, and a Perspex box.
inline const std::string kBinaryBeads2mm =
    "materials:\n"
    "  glass: {density: 2500, shear_modulus: 1.0e7, poisson: 0.25}\n"
    "  blue: {density: 2500, shear_modulus: 1.0e7, poisson: 0.25}\n"
    "  perspex: {density: 1190, shear_modulus: 1.0e8, poisson: 0.25}\n"
    "interactions:\n"
    "  - {pair: [glass, glass], restitution: 0.5, friction: 0.5, rolling_friction: 0.1}\n"
    "  - {pair: [blue, blue], restitution: 0.5, friction: 0.5, rolling_friction: 0.1}\n"
    "  - {pair: [glass, blue], restitution: 0.5, friction: 0.5, rolling_friction: 0.1}\n"
    "  - {pair: [glass, perspex], restitution: 0.5, friction: 0.3, rolling_friction: 0.1}\n"
    "  - {pair: [blue, perspex], restitution: 0.5, friction: 0.3, rolling_friction: 0.1}\n"
    "shapes:\n"
    "  bead: {sphere: 1.0e-3}\n";

/// A small binary heap of those beads (about 110), with the segregation section.
inline const std::string kBinaryBeadHeap =
    "seed: 5\n"
    "heap:\n"
    "  box: {width: 0.05, depth: 0.016, height: 0.04, material: perspex}\n"
    "  funnel: {top_diameter: 0.035, outlet_diameter: 0.013, stem_length: 0.004, outlet_height: 0.03}\n"
    "  feed:\n"
    "    - {shape: bead, material: glass, mass_rate: 0.015, total_mass: 0.0006}\n"
    "    - {shape: bead, material: blue, mass_rate: 0.015, total_mass: 0.0006}\n"
    "  settle: {speed: 0.01, time: 0.05}\n"
    "  max_time: 3\n"
    "  segregation:\n"
    "    colours: {glass: '#f2f2f2', blue: '#1f4fd1'}\n"
    "    front_view: {px_per_mm: 10, bin_mm: 2.5, min_fill: 0.3}\n"
    "    layers: {thickness_mm: 8, bins_x: 5, bins_z: 2}\n"
    "    whole: {bins: [5, 1, 2]}\n"
    "    min_particles: 2\n";

}  // namespace pb::test
