#pragma once
/// The walls as triangles, for ParaView: planes and infinite cylinders cut to the scene,
/// boxes and meshes as they are, each at its displacement at the simulation's time.
#include <Eigen/Geometry>
#include <filesystem>

#include "pb/core/tri_mesh.hpp"
#include "pb/dem/scenario.hpp"
#include "pb/dem/simulation.hpp"

namespace pb::dem {

/// The region the scene occupies: the domain if set, else the bounds of the finite walls,
/// particles and factory regions (at least 1 mm across).
Eigen::AlignedBox3d scene_extent(const Scenario& s);

/// Wall `w` at rest as triangles; planes and cylinders are cut to `extent` (an unbounded
/// wall that misses it gives an empty mesh).
TriMesh wall_surface(const Wall& w, const Eigen::AlignedBox3d& extent);

/// True if any wall moves (its displacement or rotation changes with time).
bool walls_move(const Scenario& s);

/// Every wall at the simulation's time, as VTK PolyData: cell data `wall` (its index),
/// field data `wall_names`.
void write_walls_vtp(const std::filesystem::path& path, const Simulation& sim);

}  // namespace pb::dem
