// Rendering set-up: view basis, window, slab selection and the sphere → pixel transform;
// the drawing itself is in osmesa_renderer.cpp.
#include "pb/imaging/render.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "osmesa_renderer.hpp"
#include "pb/core/error.hpp"
#include "pb/core/json_file.hpp"
#include "pb/core/parse_numbers.hpp"

namespace pb::imaging {
namespace {

constexpr int kMaxImageSide = 16384;  // llvmpipe's largest framebuffer side

Eigen::Vector3d parse_vector(const std::string& text, const std::string& what) {
  try {
    const auto v = parse_number_list(text, what, 3);
    return {v[0], v[1], v[2]};
  } catch (const Error&) {
    throw Error(fmt::format("{}: '{}' is not front, back or a direction dx,dy,dz", what, text));
  }
}

/// The default colours for materials the user did not list.
Rgb default_colour(std::size_t i) {
  static const Rgb table[] = {{242, 242, 242}, {31, 79, 209}, {214, 39, 40}, {44, 160, 44},
                              {255, 127, 14},  {148, 103, 189}, {140, 86, 75}, {227, 119, 194}};
  return table[i % std::size(table)];
}

}  // namespace

bool ViewMapping::in_slab(const Eigen::Vector3d& c, double r) const {
  if (!slab) return true;
  const double d = depth_from_wall(c);
  return d + r >= (*slab)[0] && d - r <= (*slab)[1];
}

ViewMapping parse_view(const std::string& text) {
  ViewMapping m;
  m.view = text;
  if (text == "front") return m;  // along +y, right = +x, up = +z
  if (text == "back") {
    m.dir = {0, -1, 0};
    m.right = {-1, 0, 0};
    return m;
  }
  const Eigen::Vector3d d = parse_vector(text, "--view");
  if (d.norm() < 1e-12) throw Error("--view: the direction must not be zero");
  m.dir = d.normalized();
  const Eigen::Vector3d hint = std::abs(m.dir.z()) > 0.999 ? Eigen::Vector3d(0, 1, 0) : Eigen::Vector3d(0, 0, 1);
  m.right = m.dir.cross(hint).normalized();
  m.up = m.right.cross(m.dir);
  return m;
}

nlohmann::json to_json(const ViewMapping& m) {
  nlohmann::json j = {{"view", m.view},
                      {"dir", {m.dir.x(), m.dir.y(), m.dir.z()}},
                      {"right", {m.right.x(), m.right.y(), m.right.z()}},
                      {"up", {m.up.x(), m.up.y(), m.up.z()}},
                      {"u0", m.u0},
                      {"v_top", m.v_top},
                      {"px_per_m", m.px_per_m},
                      {"px_per_mm", m.px_per_m * 1e-3},
                      {"width", m.width},
                      {"height", m.height},
                      {"wall", m.wall}};
  j["slab"] = m.slab ? nlohmann::json{(*m.slab)[0], (*m.slab)[1]} : nlohmann::json(nullptr);
  return j;
}

ViewMapping view_mapping_from_json(const nlohmann::json& j, const std::string& what) {
  try {
    ViewMapping m;
    auto vec = [&](const char* key) {
      const auto& a = j.at(key);
      return Eigen::Vector3d(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>());
    };
    m.view = j.at("view").get<std::string>();
    m.dir = vec("dir");
    m.right = vec("right");
    m.up = vec("up");
    m.u0 = j.at("u0").get<double>();
    m.v_top = j.at("v_top").get<double>();
    m.px_per_m = j.at("px_per_m").get<double>();
    m.width = j.at("width").get<int>();
    m.height = j.at("height").get<int>();
    m.wall = j.at("wall").get<double>();
    if (!j.at("slab").is_null()) m.slab = std::array<double, 2>{j["slab"].at(0).get<double>(), j["slab"].at(1).get<double>()};
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not a render description ({})", what, e.what()));
  }
}

RenderInfo read_render_info(const std::filesystem::path& path) {
  const std::string file = path.string();
  const nlohmann::json j = read_json_file(path);
  RenderInfo info;
  std::string key;
  try {
    if (!j.is_object()) throw Error(fmt::format("{}: not a render description (not a JSON object)", file));
    if (j.contains(key = "colours"))
      for (const auto& [name, hex] : j.at(key).items())
        info.colours.push_back({name, parse_colour(hex.get<std::string>(), fmt::format("{}: colours.{}", file, name))});
    if (j.contains(key = "background")) info.background = parse_colour(j.at(key).get<std::string>(), file + ": background");
    if (j.contains(key = "mapping")) {
      const auto& m = j.at(key);
      if (m.contains("px_per_mm")) info.px_per_mm = m.at("px_per_mm").get<double>();
      if (!(info.px_per_mm >= 0) || !std::isfinite(info.px_per_mm))
        throw Error(fmt::format("{}: mapping.px_per_mm must be a positive number", file));
      if (m.contains("view")) info.mapping = view_mapping_from_json(m, file);
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: {}: wrong type ({})", file, key, e.what()));
  }
  return info;
}

RenderResult render_spheres(const SphereTable& table, const RenderOptions& o) {
  RenderResult res;
  ViewMapping m = parse_view(o.view);

  // Region: the given box, or the spheres' bounding box.
  Eigen::AlignedBox3d region;
  if (o.region) {
    region = *o.region;
  } else {
    for (const auto& s : table.spheres) {
      region.extend(s.centre - Eigen::Vector3d::Constant(s.radius));
      region.extend(s.centre + Eigen::Vector3d::Constant(s.radius));
    }
  }
  require(!region.isEmpty(), "render: the region is empty");
  // Window: the region's corners projected on (right, up); the wall is the region's face nearest the eye.
  double umin = std::numeric_limits<double>::max(), umax = -umin, vmin = umin, vmax = -umin, wmin = umin;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p = region.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
    umin = std::min(umin, p.dot(m.right));
    umax = std::max(umax, p.dot(m.right));
    vmin = std::min(vmin, p.dot(m.up));
    vmax = std::max(vmax, p.dot(m.up));
    wmin = std::min(wmin, p.dot(m.dir));
  }
  if (!o.region) {
    const double pad = o.margin * std::max(umax - umin, vmax - vmin);
    umin -= pad, umax += pad, vmin -= pad, vmax += pad;
  }
  m.wall = wmin;
  m.slab = o.slab;
  const double wu = umax - umin, wv = vmax - vmin;
  require(wu > 0 && wv > 0, "render: the window has zero width or height (all spheres in one line?)");
  require(std::isfinite(wu) && std::isfinite(wv), "render: the spheres' extent is not finite (coordinates of ~1e300?)");
  if (o.px_per_m > 0) {
    m.px_per_m = o.px_per_m;
    // In double first: a huge extent is refused here, not wrapped around as an int.
    const double want_w = o.width > 0 ? o.width : std::ceil(wu * m.px_per_m - 1e-9);
    const double want_h = o.height > 0 ? o.height : std::ceil(wv * m.px_per_m - 1e-9);
    if (want_w > kMaxImageSide || want_h > kMaxImageSide)
      throw Error(fmt::format("render: image size {:.0f}×{:.0f} px is outside 1–{} px per side (change --px-per-mm)", want_w,
                              want_h, kMaxImageSide));
    m.width = static_cast<int>(want_w);
    m.height = static_cast<int>(want_h);
    m.u0 = umin;
    m.v_top = vmax;
  } else {
    require(o.width > 0 && o.height > 0, "render: give --px-per-mm or both --width and --height");
    m.width = o.width;
    m.height = o.height;
    m.px_per_m = std::min(o.width / wu, o.height / wv);  // fit, centred
    m.u0 = 0.5 * (umin + umax) - 0.5 * o.width / m.px_per_m;
    m.v_top = 0.5 * (vmin + vmax) + 0.5 * o.height / m.px_per_m;
  }
  if (m.width < 1 || m.height < 1 || m.width > kMaxImageSide || m.height > kMaxImageSide ||
      static_cast<double>(m.width) * m.height > kMaxImagePixels)
    throw Error(fmt::format("render: image size {}×{} px is outside 1–{} px per side or above {:.0f} megapixels (change "
                            "--px-per-mm)",
                            m.width, m.height, kMaxImageSide, kMaxImagePixels / 1e6));

  // Colours per material index of the table.
  for (std::size_t i = 0; i < table.materials.size(); ++i) {
    PaletteEntry e{table.materials[i], default_colour(i)};
    for (const auto& c : o.colours)
      if (c.name == e.name) e.colour = c.colour;
    res.colours.push_back(e);
  }

  // Select and transform; depth in pixels from the nearest selected surface.
  detail::ImpostorBatch batch;
  batch.width = m.width;
  batch.height = m.height;
  batch.shaded = o.mode == RenderMode::shaded;
  batch.background = o.background;
  double near = std::numeric_limits<double>::max(), far = -near;
  std::vector<const ElementSphere*> chosen;
  chosen.reserve(table.spheres.size());
  for (const auto& s : table.spheres) {
    if (o.region && !o.region->contains(s.centre)) continue;
    if (!m.in_slab(s.centre, s.radius)) continue;
    chosen.push_back(&s);
    near = std::min(near, s.centre.dot(m.dir) - s.radius);
    far = std::max(far, s.centre.dot(m.dir) + s.radius);
  }
  if (chosen.empty()) throw Error("render: no spheres in the region/slab to draw");
  batch.spheres.reserve(4 * chosen.size());
  batch.colours.reserve(4 * chosen.size());
  const double v_bottom = m.v_top - m.height / m.px_per_m;
  for (const auto* s : chosen) {
    batch.spheres.push_back(static_cast<float>((s->centre.dot(m.right) - m.u0) * m.px_per_m));
    batch.spheres.push_back(static_cast<float>((s->centre.dot(m.up) - v_bottom) * m.px_per_m));
    batch.spheres.push_back(static_cast<float>((s->centre.dot(m.dir) - near) * m.px_per_m));
    batch.spheres.push_back(static_cast<float>(s->radius * m.px_per_m));
    const Rgb c = res.colours[s->material].colour;
    batch.colours.insert(batch.colours.end(), {c.r, c.g, c.b, 255});
  }
  batch.depth_range = static_cast<float>((far - near) * m.px_per_m + 1.0);
  const auto t0 = std::chrono::steady_clock::now();
  res.image = detail::draw_impostors(batch);
  res.gl_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.spheres_drawn = static_cast<long>(chosen.size());
  res.mapping = m;
  return res;
}

}  // namespace pb::imaging

namespace pb::imaging {

nlohmann::json render_info_json(const RenderResult& r, const RenderOptions& o, const std::string& source) {
  nlohmann::json info = {{"source", source},
                         {"mode", o.mode == RenderMode::shaded ? "shaded" : "id"},
                         {"background", to_hex(o.background)},
                         {"spheres_drawn", r.spheres_drawn},
                         {"gl_seconds", r.gl_seconds},
                         {"mapping", to_json(r.mapping)}};
  nlohmann::json colours = nlohmann::json::object();
  for (const auto& c : r.colours) colours[c.name] = to_hex(c.colour);
  info["colours"] = colours;
  info["units"] = {{"lengths", "m"}, {"gl_seconds", "s"}, {"px_per_m", "1/m"}};
  return info;
}

}  // namespace pb::imaging
