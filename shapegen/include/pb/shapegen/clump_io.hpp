#pragma once
/// CLUMP.json (schema in docs/shapegen.md) and the sphere-table exports.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pb/shapegen/clump_builder.hpp"
#include "pb/shapegen/mesh_io.hpp"

namespace pb::shapegen {

enum class OutputFrame { principal, mesh };

/// Everything that goes into CLUMP.json.
struct ClumpRecord {
  std::string source;              ///< input mesh path
  std::string units;               ///< input units
  MeshReport mesh_report;
  MassProperties mesh;             ///< mesh frame
  int mesh_triangles = 0;
  Clump clump;                     ///< mesh frame
  OutputFrame frame = OutputFrame::principal;
};

/// The JSON document; spheres and mass properties expressed in `record.frame`.
nlohmann::json clump_to_json(const ClumpRecord& record);

/// Spheres of `record` in its output frame.
std::vector<Sphere> spheres_in_output_frame(const ClumpRecord& record);

enum class ExportFormat { csv, liggghts, yade, edem, vtk };
/// Parses "csv", "liggghts", "yade", "edem", "vtk"; throws pb::Error otherwise.
ExportFormat parse_export_format(const std::string& name);
/// File name of an export next to CLUMP.json: clump.csv, clump.liggghts.txt, ...
std::filesystem::path export_path(const std::filesystem::path& clump_json, ExportFormat f);
/// Writes one export atomically. Coordinates in metres. liggghts: the sphere file about the
/// centre of mass and, beside it, <stem>.liggghts.in with the template fix for `density`
/// [kg/m^3]; yade: the textClumps file and <stem>.yade.py with a clumpTemplate.
void write_export(const std::filesystem::path& path, ExportFormat format, const std::vector<Sphere>& spheres,
                  double density = 1000.0, const std::string& source = "");
/// VTK XML PolyData (.vtp): one point per sphere with "radius" and "diameter" arrays.
void write_spheres_vtp(const std::filesystem::path& path, const std::vector<Sphere>& spheres);

/// Reads the "spheres" of a CLUMP.json (body frame unless it says otherwise).
std::vector<Sphere> read_clump_spheres(const std::filesystem::path& path);

}  // namespace pb::shapegen
