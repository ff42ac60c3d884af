#pragma once
/// ParaView output of point sets (sphere centres with radii and other per-point data) and of
/// triangle surfaces (walls) as
/// VTK XML PolyData, raw appended binary (~50x faster to write than base64), atomically.
/// The implementation is the only VTK translation unit (target pb_vtkio).
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pb/core/tri_mesh.hpp"

namespace pb {

struct PointCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::pair<std::string, std::vector<double>>> scalars;           ///< one value per point
  std::vector<std::pair<std::string, std::vector<int>>> integers;             ///< one value per point
  std::vector<std::pair<std::string, std::vector<Eigen::Vector3d>>> vectors;  ///< one vector per point
  std::string active_scalars;  ///< array ParaView colours/scales by default
  /// Field data (not per point): named lists of strings, e.g. the material names indexed by
  /// a per-point integer id.
  std::vector<std::pair<std::string, std::vector<std::string>>> field_strings;
};

/// Writes `cloud` with one vertex cell per point. Throws pb::Error naming the path.
void write_point_cloud_vtp(const std::filesystem::path& path, const PointCloud& cloud);

/// Triangles with per-triangle integers (e.g. the wall index) and string field data (e.g.
/// the wall names by index).
struct Surface {
  TriMesh mesh;
  std::vector<std::pair<std::string, std::vector<int>>> cell_integers;  ///< one value per face
  std::vector<std::pair<std::string, std::vector<std::string>>> field_strings;
};

/// Writes `surface` as PolyData triangles, atomically. Throws pb::Error naming the path.
void write_surface_vtp(const std::filesystem::path& path, const Surface& surface);

}  // namespace pb
