#pragma once
/// Triangle-mesh files through assimp: STL (ascii/binary), OBJ, PLY and OFF; no other format.
#include <filesystem>
#include <string>

#include "pb/core/tri_mesh.hpp"

namespace pb {

/// Reads all triangles of `path` (identical vertices joined) and converts them to metres.
/// Throws a one-line pb::Error prefixed by `what` for a missing, empty, unreadable or
/// non-mesh file, fewer than 4 triangles/vertices, or a non-finite coordinate. The mesh is
/// not checked for closedness (walls may be open; shapegen validates grains).
TriMesh read_mesh_file(const std::filesystem::path& path, double metres_per_unit,
                       const std::string& what);

/// Binary STL writer (coordinates divided by `metres_per_unit`), written atomically.
void write_stl_binary(const std::filesystem::path& path, const TriMesh& mesh,
                      double metres_per_unit = 1e-3);

}  // namespace pb
