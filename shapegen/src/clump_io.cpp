#include "pb/shapegen/clump_io.hpp"

#include <fmt/format.h>

#include <fstream>

#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/shapegen/code_exports.hpp"

namespace pb::shapegen {
namespace {
using nlohmann::json;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json mat(const Eigen::Matrix3d& m) {
  json a = json::array();
  for (int r = 0; r < 3; ++r) a.push_back(json::array({m(r, 0), m(r, 1), m(r, 2)}));
  return a;
}

/// Frame in which the record's output is expressed (identity for the mesh frame).
PrincipalFrame output_frame(const ClumpRecord& r) {
  if (r.frame == OutputFrame::principal) return principal_frame(r.mesh);
  return PrincipalFrame{};
}

}  // namespace

std::vector<Sphere> spheres_in_output_frame(const ClumpRecord& record) {
  const PrincipalFrame f = output_frame(record);
  std::vector<Sphere> out = record.clump.spheres;
  for (auto& s : out) s.centre = f.rotation.transpose() * (s.centre - f.translation);
  return out;
}

json clump_to_json(const ClumpRecord& r) {
  const PrincipalFrame body = principal_frame(r.mesh);
  const PrincipalFrame out = output_frame(r);
  const MassProperties mesh = to_frame(r.mesh, out);
  const MassProperties clump = to_frame(r.clump.properties, out);
  const double d_v = equivalent_diameter(r.mesh.volume);
  json j;
  j["format"] = "powderbench.clump";
  j["version"] = 1;
  j["units"] = {{"lengths", "m"}, {"volume", "m^3"}, {"inertia", "m^5 (unit density: times the density for kg m^2)"},
                {"surface_distances", "d_v (volume-equivalent diameters)"}};
  j["source"] = {{"file", r.source},
                 {"units", r.units},
                 {"input_vertices", r.mesh_report.input_vertices},
                 {"input_triangles", r.mesh_report.input_faces},
                 {"reoriented_faces", r.mesh_report.reoriented_faces},
                 {"removed_degenerate_faces", r.mesh_report.removed_degenerate_faces},
                 {"filled_holes", r.mesh_report.filled_holes},
                 {"self_intersecting", r.mesh_report.self_intersecting},
                 {"warnings", r.mesh_report.warnings}};
  j["frame"] = r.frame == OutputFrame::principal ? "principal" : "mesh";
  j["transform"] = {{"maps", "body (principal) frame to mesh frame: x_mesh = rotation * x_body + translation"},
                    {"rotation", mat(body.rotation)},
                    {"translation", vec(body.translation)}};
  j["mesh"] = {{"volume", mesh.volume},
               {"centroid", vec(mesh.centroid)},
               {"inertia", mat(mesh.inertia)},
               {"principal_moments", vec(principal_moments(r.mesh.inertia))},
               {"equivalent_diameter", d_v},
               {"triangles", r.mesh_triangles}};
  j["clump"] = {{"n_spheres", r.clump.spheres.size()},
                {"volume", clump.volume},
                {"centroid", vec(clump.centroid)},
                {"inertia", mat(clump.inertia)},
                {"principal_moments", vec(principal_moments(r.clump.properties.inertia))},
                {"sphere_volume_sum", r.clump.sphere_volume_sum}};
  const auto& q = r.clump.quality;
  j["quality"] = {{"iou", q.iou},
                  {"volume_ratio", q.volume_ratio},
                  {"centroid_offset", q.centroid_offset},
                  {"surface_distance_mean", q.surface_distance_mean},
                  {"surface_distance_max", q.surface_distance_max},
                  {"inertia_error", q.inertia_error},
                  {"distances_in", "fractions of the equivalent diameter d_v"}};
  json spheres = json::array();
  for (const auto& s : spheres_in_output_frame(r))
    spheres.push_back(json::array({s.centre.x(), s.centre.y(), s.centre.z(), s.radius}));
  j["spheres"] = spheres;
  j["seconds"] = r.clump.seconds;
  return j;
}

ExportFormat parse_export_format(const std::string& name) {
  if (name == "csv") return ExportFormat::csv;
  if (name == "liggghts") return ExportFormat::liggghts;
  if (name == "yade") return ExportFormat::yade;
  if (name == "edem") return ExportFormat::edem;
  if (name == "vtk" || name == "vtp") return ExportFormat::vtk;
  throw Error(fmt::format("shape: --export: unknown format '{}' (use csv, liggghts, yade, edem, vtk)", name));
}

std::filesystem::path export_path(const std::filesystem::path& clump_json, ExportFormat f) {
  auto base = clump_json;
  base.replace_extension();
  const char* suffix = "";
  switch (f) {
    case ExportFormat::csv: suffix = ".csv"; break;
    case ExportFormat::liggghts: suffix = ".liggghts.txt"; break;
    case ExportFormat::yade: suffix = ".yade.txt"; break;
    case ExportFormat::edem: suffix = ".edem.csv"; break;
    case ExportFormat::vtk: suffix = ".vtp"; break;
  }
  return base.string() + suffix;
}

namespace {

/// <stem>.NAME for an export path <stem>.liggghts.txt / <stem>.yade.txt.
std::filesystem::path sibling(const std::filesystem::path& path, const char* ext) {
  auto p = path;
  return p.replace_extension(ext);
}

}  // namespace

void write_export(const std::filesystem::path& path, ExportFormat format, const std::vector<Sphere>& input,
                  double density, const std::string& source) {
  if (format == ExportFormat::vtk) return write_spheres_vtp(path, input);
  const std::string from = source.empty() ? path.filename().string() : source;
  std::vector<Sphere> spheres = input;
  if (format == ExportFormat::liggghts || format == ExportFormat::yade) {
    require(density > 0 && std::isfinite(density), "shape: --density must be positive");
    const CentredClump c = centred_clump(input);
    spheres = c.spheres;
    if (format == ExportFormat::liggghts)
      write_file_atomic(sibling(path, ".in"), liggghts_template(c, path.filename().string(), density, from));
    else
      write_file_atomic(sibling(path, ".py"), yade_script(c, from));
  }
  write_file_atomic(path, [&](std::ostream& os) {
    switch (format) {
      case ExportFormat::csv:
        os << "x [m],y [m],z [m],r [m]\n";
        for (const auto& s : spheres)
          os << fmt::format("{:.9g},{:.9g},{:.9g},{:.9g}\n", s.centre.x(), s.centre.y(), s.centre.z(), s.radius);
        break;
      case ExportFormat::liggghts:
        // `fix ID all particletemplate/multisphere ... nspheres N ... spheres file PATH`:
        // one "x y z r" per line, metres, about the centre of mass (the .in file's mass and
        // inertia assume it there).
        for (const auto& s : spheres)
          os << fmt::format("{:.9g} {:.9g} {:.9g} {:.9g}\n", s.centre.x(), s.centre.y(), s.centre.z(), s.radius);
        break;
      case ExportFormat::yade:
        // yade.ymport.textClumps: "x y z r clumpId" per line, '#' comments.
        os << "# x y z r clumpId (metres), for yade.ymport.textClumps\n";
        for (const auto& s : spheres)
          os << fmt::format("{:.9g} {:.9g} {:.9g} {:.9g} 0\n", s.centre.x(), s.centre.y(), s.centre.z(), s.radius);
        break;
      case ExportFormat::edem:
        // EDEM multi-sphere template import (Creator > Particle > Import): X,Y,Z,Radius.
        os << "X (m),Y (m),Z (m),Radius (m)\n";
        for (const auto& s : spheres)
          os << fmt::format("{:.9g},{:.9g},{:.9g},{:.9g}\n", s.centre.x(), s.centre.y(), s.centre.z(), s.radius);
        break;
      case ExportFormat::vtk: break;
    }
  });
}

std::vector<Sphere> read_clump_spheres(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("clump: cannot read '{}'", path.string()));
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw Error(fmt::format("clump: '{}' is not valid JSON: {}", path.string(), e.what()));
  }
  if (!j.contains("spheres") || !j["spheres"].is_array() || j["spheres"].empty())
    throw Error(fmt::format("clump: '{}' has no 'spheres' array", path.string()));
  std::vector<Sphere> out;
  for (std::size_t i = 0; i < j["spheres"].size(); ++i) {
    const auto& s = j["spheres"][i];
    if (!s.is_array() || s.size() != 4 || !std::all_of(s.begin(), s.end(), [](const json& v) { return v.is_number(); }))
      throw Error(fmt::format("clump: '{}': spheres[{}] must be [x, y, z, r]", path.string(), i));
    Sphere sp{Eigen::Vector3d(s[0].get<double>(), s[1].get<double>(), s[2].get<double>()), s[3].get<double>()};
    if (!sp.centre.allFinite() || !(sp.radius > 0) || !std::isfinite(sp.radius))
      throw Error(fmt::format("clump: '{}': spheres[{}] needs finite coordinates and radius > 0", path.string(), i));
    out.push_back(sp);
  }
  return out;
}

}  // namespace pb::shapegen
