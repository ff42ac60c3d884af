#pragma once
/// ParaView output of point sets (sphere centres with radii and other per-point data) as
/// VTK XML PolyData, raw appended binary (~50x faster to write than base64), atomically.
/// The implementation is the only VTK translation unit (target pb_vtkio).
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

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

}  // namespace pb
