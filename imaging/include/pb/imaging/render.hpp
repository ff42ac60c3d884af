#pragma once
/// Off-screen orthographic rendering of element spheres (OSMesa, ray-cast sphere impostors).
/// `id` mode gives flat exact material colours (no lighting, no anti-aliasing) so every
/// pixel is exactly one class; `shaded` is a lit presentation image.
#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>
#include <filesystem>
#include <optional>
#include <vector>
#include <string>

#include "pb/imaging/colour.hpp"
#include "pb/imaging/image.hpp"
#include "pb/imaging/sphere_table.hpp"

namespace pb::imaging {

/// How world coordinates map to the image: orthographic along `dir`; image right = `right`,
/// image up = `up`. Pixel (i, j) (j from the top row) has its centre at
/// u = u0 + (i + ½)/s, v = v_top − (j + ½)/s, with u = x·right, v = x·up and s = px_per_m.
struct ViewMapping {
  std::string view = "front";
  Eigen::Vector3d dir{0, 1, 0}, right{1, 0, 0}, up{0, 0, 1};
  double u0 = 0, v_top = 0, px_per_m = 1;
  int width = 0, height = 0;
  double wall = 0;                         ///< depth coordinate x·dir of the viewed wall
  std::optional<std::array<double, 2>> slab;  ///< depth range [m] from the wall, if any

  /// Continuous pixel coordinates (x to the right, y down from the top edge) of point p.
  Eigen::Vector2d to_pixel(const Eigen::Vector3d& p) const {
    return {(p.dot(right) - u0) * px_per_m, (v_top - p.dot(up)) * px_per_m};
  }
  double depth_from_wall(const Eigen::Vector3d& p) const { return p.dot(dir) - wall; }
  /// True if a sphere (centre, radius) intersects the slab (always true without a slab).
  bool in_slab(const Eigen::Vector3d& c, double r) const;
};

/// "front" (along +y: right = +x, up = +z), "back" (along −y: right = −x, up = +z), or a
/// direction "dx,dy,dz" (up is +z projected, or +y when looking along z).
ViewMapping parse_view(const std::string& text);

nlohmann::json to_json(const ViewMapping& m);
ViewMapping view_mapping_from_json(const nlohmann::json& j, const std::string& what);

/// What `render` writes beside its image (<stem>.render.json), as `image analyse` reads it.
struct RenderInfo {
  std::vector<PaletteEntry> colours;   ///< material colours, in the file's order
  std::optional<Rgb> background;
  double px_per_mm = 0.0;              ///< 0: none recorded
  std::optional<ViewMapping> mapping;  ///< the camera, for sphere counts behind each bin
};
/// Reads a render description; a missing key is simply absent, a wrong type or value is a
/// pb::Error naming the file and the key.
RenderInfo read_render_info(const std::filesystem::path& path);

enum class RenderMode { id, shaded };

struct RenderOptions {
  std::string view = "front";
  double px_per_m = 0;          ///< 0: fit width × height
  int width = 0, height = 0;    ///< 0: from the window and px_per_m
  std::optional<Eigen::AlignedBox3d> region;  ///< default: the spheres' bounding box (+ margin)
  std::optional<std::array<double, 2>> slab;  ///< [m] from the viewed wall of the region
  RenderMode mode = RenderMode::id;
  std::vector<PaletteEntry> colours;  ///< per material; materials not listed get a default
  Rgb background{0, 0, 0};
  double margin = 0.02;  ///< relative window margin when the region is the spheres' box
};

struct RenderResult {
  Image image;
  ViewMapping mapping;
  std::vector<PaletteEntry> colours;  ///< the colour used for each material of the table
  long spheres_drawn = 0;
  double gl_seconds = 0;  ///< context, upload, draw and read-back
};

/// Renders the table. Throws pb::Error for an empty selection, a bad size or no GL context.
RenderResult render_spheres(const SphereTable& table, const RenderOptions& options);

/// The description written beside a render (<stem>.render.json) that read_render_info reads.
nlohmann::json render_info_json(const RenderResult& r, const RenderOptions& options, const std::string& source);

}  // namespace pb::imaging
