#pragma once
/// Mesh import (assimp: STL ascii/binary and the other formats assimp reads) and
/// validation/repair (CGAL). Every failure is a pb::Error naming the file and the problem.
#include <filesystem>
#include <string>
#include <vector>

#include "pb/core/mesh_file.hpp"
#include "pb/shapegen/tri_mesh.hpp"

namespace pb::shapegen {

struct MeshLoadOptions {
  double metres_per_unit = 1e-3;   ///< STL carries no units; tomography exports mm
  bool repair = false;             ///< fill holes, drop degenerate faces
  bool check_self_intersection = true;
};

/// What validation found and changed (all counts are of faces/holes).
struct MeshReport {
  int input_vertices = 0;
  int input_faces = 0;
  int reoriented_faces = 0;        ///< faces flipped for a consistent outward orientation
  int removed_degenerate_faces = 0;
  int filled_holes = 0;
  bool self_intersecting = false;
  std::vector<std::string> warnings;
};

/// Reads `path`, converts to metres, validates (closed, manifold, oriented outward, no
/// degenerate faces, finite coordinates, positive volume) and repairs when asked.
TriMesh load_mesh(const std::filesystem::path& path, const MeshLoadOptions& options,
                  MeshReport* report = nullptr);

/// Validates/repairs an in-memory mesh in place. `name` is used in error messages.
void validate_mesh(TriMesh& mesh, const std::string& name, const MeshLoadOptions& options,
                   MeshReport& report);

using pb::write_stl_binary;

}  // namespace pb::shapegen
