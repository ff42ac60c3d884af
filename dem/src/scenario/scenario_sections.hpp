#pragma once
// The scenario reader's sections, one file each (read_*.cpp).
#include <vector>

#include "pb/core/config_node.hpp"
#include "pb/core/sphere.hpp"
#include "pb/dem/scenario.hpp"

namespace pb::dem {

void read_materials(const ConfigNode& root, Scenario& s);     // materials, interactions
void read_shapes(const ConfigNode& root, Scenario& s);        // shapes
void read_bodies(const ConfigNode& root, Scenario& s);        // particles, factories
void read_walls(const ConfigNode& root, Scenario& s);         // walls
void read_output(const ConfigNode& root, Scenario& s);        // output, domain

/// [[x, y, z, r], …] with r > 0.
std::vector<Sphere> sphere_list(const ConfigNode& n);
/// The spheres of a clump file named by node `n` ("file.json", or "sweep.json#N" for the
/// N-sphere row of a `shape --sweep` output); errors name n's key.
std::vector<Sphere> clump_file_spheres(const ConfigNode& n, const std::filesystem::path& file);

}  // namespace pb::dem
