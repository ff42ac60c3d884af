#include "pb/imaging/segregation.hpp"

#include <fmt/format.h>

#include <cmath>

#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/imaging/bins3d.hpp"

namespace pb::imaging {
namespace {

/// Runs one part; its errors name it ("segregation front_view: …").
template <class F>
auto part(const char* name, F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    throw Error(fmt::format("segregation {}: {}", name, e.what()));
  }
}

/// What a pixel-bin analysis reports per material, without the per-bin lists.
nlohmann::json image_summary(const nlohmann::json& report) {
  nlohmann::json m = nlohmann::json::object();
  for (const auto& [name, e] : report.at("materials").items())
    m[name] = {{"mean", e.at("mean")}, {"cov", e.at("cov")}, {"cov_r", e.at("cov_r")}, {"s_n", e.at("s_n")}};
  return {{"layout", report.at("layout")},         {"bins_used", report.at("bins_used")},
          {"bins_dropped", report.at("bins_dropped")}, {"dropped", report.at("dropped")},
          {"cov_r_source", report.at("cov_r_source")}, {"materials", m}};
}

/// A bins3d layer (or the whole heap): per material CoV, CoV_r, S_n by number and by mass.
nlohmann::json bins_summary(const nlohmann::json& materials) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, e] : materials.items()) {
    nlohmann::json m;
    for (const char* basis : {"number", "mass"}) {
      const auto& b = e.at(basis);
      m[basis] = {{"mean", b.at("mean")}, {"cov", b.at("cov")}, {"cov_r", b.at("cov_r")}, {"s_n", b.at("s_n")}};
    }
    out[name] = m;
  }
  return out;
}

nlohmann::json layer_summary(const nlohmann::json& layer) {
  return {{"layer", layer.at("layer")},
          {"y_min", layer.at("y_min")},
          {"y_max", layer.at("y_max")},
          {"bins_used", layer.at("bins_used")},
          {"materials", bins_summary(layer.at("materials"))}};
}

}  // namespace

SegregationResult analyse_segregation(const SphereTable& spheres, const ParticleSet& particles,
                                      const SegregationOptions& o) {
  require(!o.region.isEmpty() && (o.region.sizes().array() > 0).all(), "segregation: the region is empty");
  SegregationResult res;
  nlohmann::json& r = res.report;
  const Eigen::Vector3d size = o.region.sizes();

  if (o.front_view) {
    res.front = part("front_view", [&] {
      RenderOptions& ro = res.front_render;
      ro.view = "front";
      ro.px_per_m = o.px_per_mm * 1e3;
      ro.region = o.region;
      ro.mode = RenderMode::id;
      ro.colours = o.colours;
      // Every sphere drawn, as the camera sees through the wall (gaps show those behind);
      // the slab only says which particles a bin's N counts.
      RenderResult rr = render_spheres(spheres, ro);
      rr.mapping.slab = std::array<double, 2>{0.0, o.slab};
      return rr;
    });
    ImageAnalysisOptions& ao = res.front_options;
    ao.classify.materials = res.front->colours;
    ao.classify.background = Rgb{0, 0, 0};
    ao.bins = o.bins;
    ao.bins.px_per_mm = o.px_per_mm;
    ao.draws = o.draws;
    ao.seed = o.seed;
    ao.spheres = &spheres;
    ao.mapping = res.front->mapping;
    res.front_analysis = part("front_view", [&] { return analyse_image(res.front->image, ao); });
    res.front_analysis->report["render"] = {{"px_per_mm", o.px_per_mm}, {"slab", {0.0, o.slab}}};
    r["front_view"] = image_summary(res.front_analysis->report);
    ao.spheres = nullptr;  // the table is the caller's; the options are kept for writing only
  }

  const int nlayers = std::max(1, static_cast<int>(std::lround(size.y() / o.layer_thickness)));
  Bins3dOptions lo;
  lo.bins = {o.layer_bins[0], nlayers, o.layer_bins[1]};
  lo.region = o.region;
  lo.min_particles = o.min_particles;
  lo.draws = o.draws;
  lo.seed = o.seed;
  res.layers = part("layers", [&] { return analyse_bins3d(particles, lo); });
  nlohmann::json layers = nlohmann::json::array();
  for (const auto& l : res.layers.at("layers")) layers.push_back(layer_summary(l));
  r["layer_thickness"] = size.y() / nlayers;
  r["layers"] = layers;
  r["front_layer"] = layers.front();
  r["middle_layer"] = layers[nlayers / 2];  // the layer holding the mid-plane (its far side for an even count)

  Bins3dOptions wo = lo;
  wo.bins = o.whole_bins;
  res.whole = part("whole", [&] { return analyse_bins3d(particles, wo); });
  r["whole"] = {{"bins", res.whole.at("bins")},
                {"bins_used", res.whole.at("bins_used")},
                {"bins_dropped", res.whole.at("bins_dropped")},
                {"dropped_reason", res.whole.at("dropped_reason")},
                {"materials", bins_summary(res.whole.at("materials"))}};

  if (o.photo) {
    ImageAnalysisOptions& po = res.photo_options;
    po.classify = o.photo->classify;
    if (po.classify.materials.empty()) po.classify.materials = res.front ? res.front->colours : o.colours;
    po.bins = o.bins;
    po.bins.px_per_mm = o.photo->px_per_mm;
    po.draws = o.draws;
    po.seed = o.seed;
    res.photo_analysis = part("photo", [&] { return analyse_image(read_image(o.photo->file), po); });
    r["photo"] = image_summary(res.photo_analysis->report);
    r["photo"]["file"] = o.photo->file.string();
  }

  r["region"] = {{"min", {o.region.min().x(), o.region.min().y(), o.region.min().z()}},
                 {"max", {o.region.max().x(), o.region.max().y(), o.region.max().z()}}};
  r["particles"] = particles.particles.size();
  r["mass_basis"] = particles.mass_basis;
  r["units"] = {{"lengths", "m"}, {"concentrations", "1 (front view, photo: pixel area fractions; layers, whole: "
                                                    "number and mass fractions)"}};
  return res;
}

void write_segregation(const std::filesystem::path& dir, const SegregationResult& res) {
  std::filesystem::create_directories(dir);
  if (res.front) {
    write_png(dir / "front_id.png", res.front->image);
    write_file_atomic(dir / "front_id.render.json",
                      render_info_json(*res.front, res.front_render, "segregation").dump(2) + "\n");
    write_image_analysis(dir / "front.json", *res.front_analysis, res.front_options);
  }
  if (res.photo_analysis) write_image_analysis(dir / "photo.json", *res.photo_analysis, res.photo_options);
  write_bins3d(dir / "layers.json", res.layers);
  write_bins3d(dir / "whole.json", res.whole);
  write_file_atomic(dir / "segregation.json", res.report.dump(2) + "\n");
}

}  // namespace pb::imaging
