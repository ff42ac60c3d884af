// assimp translation unit: file import, plus the binary STL writer.
#include "pb/core/mesh_file.hpp"

#include <Eigen/Geometry>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <cctype>
#include <fstream>
#include <sstream>

#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"

namespace pb {
namespace {

std::string first_line(const std::string& s) {
  auto p = s.find('\n');
  auto line = s.substr(0, p);
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line.empty() ? "unknown error" : line;
}

/// Lower-case extension of `path` (".stl").
std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// The element counts a PLY or OFF header declares must fit in the file: assimp reserves
/// them before reading, so a 200-byte header claiming 10⁹ vertices would allocate gigabytes.
/// Minimum bytes per element: ASCII "0 0 0\n" per vertex and "3 0 1 2\n" per face; binary
/// three 1-byte coordinates and a 1-byte count plus three 1-byte indices.
void check_declared_counts(const std::filesystem::path& path, const std::string& ext, std::uintmax_t size,
                           const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  double vertices = 0, faces = 0;
  bool ascii = true;
  if (ext == ".ply") {
    for (int lines = 0; std::getline(in, line) && lines < 10000; ++lines) {
      std::istringstream ls(line);
      std::string key, kind;
      ls >> key;
      if (key == "format") ascii = (ls >> kind, kind == "ascii");
      double n = 0;
      if (key == "element" && ls >> kind >> n) (kind == "vertex" ? vertices : kind == "face" ? faces : n) = n;
      if (key == "end_header") break;
    }
  } else {  // OFF: "OFF" then "NV NF NE" (comments start with #)
    while (std::getline(in, line) && (line.empty() || line[0] == '#' || line.rfind("OFF", 0) == 0)) {
      if (line.rfind("OFF", 0) == 0 && line.size() > 3) {
        line = line.substr(3);
        break;
      }
    }
    std::istringstream ls(line);
    ls >> vertices >> faces;
  }
  const double need = ascii ? 6 * vertices + 8 * faces : 3 * vertices + 4 * faces;
  if (vertices < 0 || faces < 0 || need > static_cast<double>(size))
    throw Error(fmt::format("{}: '{}' declares {:.0f} vertices and {:.0f} faces, more than its {} bytes can hold "
                            "(a damaged header?)",
                            what, path.string(), vertices, faces, size));
}

TriMesh import_with_assimp(const std::filesystem::path& path, const std::string& what) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw Error(fmt::format("{}: '{}' does not exist", what, name));
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(fmt::format("{}: '{}' is not a regular file", what, name));
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (size == 0)
    throw Error(fmt::format("{}: '{}' is empty (0 bytes)", what, name));
  const std::string ext = lower_extension(path);
  if (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".off")
    throw Error(fmt::format("{}: '{}' is not a mesh file this reads (.stl, .obj, .ply or .off)", what, name));
  if (ext == ".ply" || ext == ".off") check_declared_counts(path, ext, size, what);
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw Error(fmt::format("{}: cannot read '{}'", what, name));
  }
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      name, aiProcess_Triangulate | aiProcess_DropNormals | aiProcess_JoinIdenticalVertices |
                aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (!scene)
    throw Error(fmt::format("{}: '{}' is not a readable mesh: {}", what, name,
                            first_line(importer.GetErrorString())));
  TriMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    const int base = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const auto& p = am->mVertices[v];
      mesh.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.faces.push_back({base + static_cast<int>(face.mIndices[0]),
                            base + static_cast<int>(face.mIndices[1]),
                            base + static_cast<int>(face.mIndices[2])});
    }
  }
  // An empty "solid ... endsolid" loads without complaint: check the counts ourselves.
  if (mesh.faces.size() < 4 || mesh.vertices.size() < 4)
    throw Error(fmt::format("{}: '{}' has {} triangles and {} vertices; a mesh needs at least 4 "
                            "of each",
                            what, name, mesh.faces.size(), mesh.vertices.size()));
  return mesh;
}

}  // namespace

TriMesh read_mesh_file(const std::filesystem::path& path, double metres_per_unit,
                       const std::string& what) {
  if (!(metres_per_unit > 0.0) || !std::isfinite(metres_per_unit))
    throw Error(fmt::format("{}: the unit scale must be positive and finite", what));
  TriMesh mesh = import_with_assimp(path, what);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      throw Error(fmt::format("{}: '{}' has a non-finite (NaN/inf) coordinate at vertex {}", what,
                              path.string(), i));
  scale_mesh(mesh, metres_per_unit);
  return mesh;
}

void write_stl_binary(const std::filesystem::path& path, const TriMesh& mesh,
                      double metres_per_unit) {
  write_file_atomic(path, [&](std::ostream& os) {
    char header[80] = {};
    std::snprintf(header, sizeof header, "powderbench binary STL");
    os.write(header, 80);
    const auto n = static_cast<std::uint32_t>(mesh.faces.size());
    os.write(reinterpret_cast<const char*>(&n), 4);
    for (const auto& f : mesh.faces) {
      float buf[12];
      const Eigen::Vector3d nrm = (mesh.vertices[f[1]] - mesh.vertices[f[0]])
                                      .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]])
                                      .normalized();
      for (int k = 0; k < 3; ++k) buf[k] = static_cast<float>(nrm[k]);
      for (int v = 0; v < 3; ++v)
        for (int k = 0; k < 3; ++k)
          buf[3 + 3 * v + k] = static_cast<float>(mesh.vertices[f[v]][k] / metres_per_unit);
      os.write(reinterpret_cast<const char*>(buf), sizeof buf);
      const std::uint16_t attr = 0;
      os.write(reinterpret_cast<const char*>(&attr), 2);
    }
  });
}

}  // namespace pb
