#include "pb/imaging/image_analysis.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/core/plot.hpp"
#include "pb/imaging/mixing_indices.hpp"
#include "report_json.hpp"

namespace pb::imaging {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using detail::number_or_null;

/// Particles visible in the image (any element sphere in the slab), by projected centroid.
struct VisibleParticles {
  std::vector<int> bin, material;
  std::vector<double> weight;
};

VisibleParticles visible_particles(const SphereTable& table, const ViewMapping& m, const PixelBinGrid& g) {
  std::unordered_map<long, bool> in_slab;
  for (const auto& s : table.spheres) in_slab[s.particle] = in_slab[s.particle] || m.in_slab(s.centre, s.radius);
  const ParticleSet set = particles_from_spheres(table);
  VisibleParticles v;
  for (const auto& p : set.particles) {
    if (!in_slab[p.id]) continue;
    const Eigen::Vector2d px = m.to_pixel(p.position);
    int b = bin_at(g, px.x(), px.y());
    if (b >= 0 && !g.bins[b].used) b = -1;
    v.bin.push_back(b);
    v.material.push_back(p.material);
    v.weight.push_back(1.0);
  }
  return v;
}

}  // namespace

ImageAnalysis analyse_image(const Image& image, const ImageAnalysisOptions& o) {
  require(o.draws >= 1, "--draws: must be at least 1");
  ImageAnalysis a;
  a.map = classify_pixels(image, o.classify);
  a.grid = count_pixel_bins(a.map, o.bins);
  const auto& mats = o.classify.materials;
  const std::size_t nmat = mats.size();
  std::vector<int> used;
  for (std::size_t k = 0; k < a.grid.bins.size(); ++k)
    if (a.grid.bins[k].used) used.push_back(static_cast<int>(k));
  if (used.empty())
    throw Error(fmt::format("image analyse: no bin reaches --min-fill {} (largest powder fraction {:.3f}); use smaller "
                            "bins or a lower --min-fill",
                            o.bins.min_fill,
                            std::accumulate(a.grid.bins.begin(), a.grid.bins.end(), 0.0,
                                            [](double m, const PixelBin& b) { return std::max(m, b.fill); })));

  // Particles per bin: exact from the simulation, estimated from pixel areas for photos.
  a.particles_per_bin.assign(a.grid.bins.size(), kNaN);
  std::string source = "not computed: give --spheres (simulation) or --particle-mm (photo)";
  std::optional<VisibleParticles> visible;
  if (o.spheres && o.mapping) {
    visible = visible_particles(*o.spheres, *o.mapping, a.grid);
    for (int k : used) a.particles_per_bin[k] = 0;
    for (int b : visible->bin)
      if (b >= 0) a.particles_per_bin[b] += 1;
    source = "particle count per bin from the sphere table (exact)";
  } else if (!o.particle_mm.empty()) {
    std::vector<double> area_px(nmat, kNaN);
    for (std::size_t i = 0; i < nmat; ++i) {
      for (const auto& [name, d] : o.particle_mm)
        if (name == mats[i].name || name == "*") area_px[i] = std::numbers::pi / 4 * d * d * o.bins.px_per_mm * o.bins.px_per_mm;
      require(std::isfinite(area_px[i]) && area_px[i] > 0,
              fmt::format("--particle-mm: no positive diameter for material '{}'", mats[i].name));
    }
    for (int k : used) {
      double n = 0;
      for (std::size_t i = 0; i < nmat; ++i) n += a.grid.bins[k].counts[i] / area_px[i];
      a.particles_per_bin[k] = n;
    }
    source = "particle count per bin estimated from pixel area per particle (--particle-mm)";
  }

  std::mt19937_64 rng(o.seed);
  nlohmann::json materials = nlohmann::json::object();
  double classified_total = 0;
  std::vector<double> material_total(nmat, 0.0);
  for (int k : used) {
    classified_total += a.grid.bins[k].classified;
    for (std::size_t i = 0; i < nmat; ++i) material_total[i] += a.grid.bins[k].counts[i];
  }
  std::vector<double> n_used;
  for (int k : used) n_used.push_back(a.particles_per_bin[k]);
  const bool have_n = std::all_of(n_used.begin(), n_used.end(), [](double n) { return std::isfinite(n) && n > 0; });
  for (std::size_t i = 0; i < nmat; ++i) {
    std::vector<double> c;
    for (int k : used) {
      const auto& b = a.grid.bins[k];
      c.push_back(b.counts[i] / b.classified);  // Eq. 3.33
    }
    const Spread s = spread(c);
    const double p = material_total[i] / classified_total;
    nlohmann::json e = {{"colour", to_hex(mats[i].colour)}, {"pixels", a.map.material_pixels[i]}, {"area_px", a.map.material_area[i]},
                        {"P", p}, {"mean", s.mean}, {"std", s.std}, {"cov", number_or_null(s.cov)}, {"bins", c}};
    const double cov_r = have_n ? random_mixture_cov(p, n_used, o.draws, rng) : kNaN;
    e["cov_r"] = number_or_null(cov_r);
    e["s_n"] = number_or_null(s.cov / cov_r);
    if (have_n) {
      const double mean_n = std::accumulate(n_used.begin(), n_used.end(), 0.0) / n_used.size();
      e["cov_r_analytic_mean_n"] = number_or_null(analytic_random_cov(p, mean_n));
    }
    if (visible) {
      const double cov_perm = permutation_cov(visible->bin, visible->material, visible->weight,
                                              static_cast<int>(a.grid.bins.size()), o.spheres->material_index(mats[i].name),
                                              o.draws, rng);
      e["cov_r_permutation"] = number_or_null(cov_perm);
      e["s_n_permutation"] = number_or_null(s.cov / cov_perm);
    }
    materials[mats[i].name] = e;
  }

  nlohmann::json& r = a.report;
  r["width"] = image.width;
  r["height"] = image.height;
  r["layout"] = a.grid.layout;
  r["px_per_mm"] = number_or_null(o.bins.px_per_mm);
  r["bin_px"] = number_or_null(a.grid.bin_px);
  r["rows"] = a.grid.rows;
  r["cols"] = a.grid.cols;
  r["min_fill"] = o.bins.min_fill;
  r["classification"] = {{"method", to_string(o.classify.method)},
                         {"mix_gamma", a.map.mix_gamma},
                         {"tolerance_delta_e", o.classify.tolerance},
                         {"background", to_hex(o.classify.background)},
                         {"background_pixels", a.map.background_pixels},
                         {"unclassified_pixels", a.map.unclassified_pixels},
                         {"outside_roi_pixels", a.map.outside_pixels}};
  r["bins_total"] = a.grid.bins.size();
  r["bins_used"] = used.size();
  r["bins_dropped"] = a.grid.bins.size() - used.size();
  nlohmann::json dropped = nlohmann::json::array();
  for (std::size_t k = 0; k < a.grid.bins.size(); ++k)
    if (!a.grid.bins[k].used)
      dropped.push_back({{"bin", k}, {"row", a.grid.bins[k].row}, {"col", a.grid.bins[k].col},
                         {"fill", a.grid.bins[k].fill}, {"reason", a.grid.bins[k].dropped}});
  r["dropped"] = dropped;
  r["used_bins"] = used;
  r["cov_r_source"] = source;
  r["random_draws"] = o.draws;
  r["seed"] = o.seed;
  r["materials"] = materials;
  r["units"] = {{"bin_coordinates", "px"}, {"px_per_mm", "1/mm"}, {"concentrations", "1 (pixel area fractions)"}, {"area_px", "px^2"},
                {"fill", "1"}};
  return a;
}

namespace {

/// Per-bin concentration of material `m` over the image, in mm above the lowest bin's bottom
/// edge (pixels when the scale is unknown), with its colour bar; unused bins grey.
plot::Map concentration_map(const PixelBinGrid& g, std::size_t m, const std::string& name, const BinOptions& bins) {
  double X0 = std::numeric_limits<double>::infinity(), Y0 = X0, X1 = -X0, Y1 = -X0;
  for (const auto& b : g.bins) X0 = std::min(X0, b.x0), X1 = std::max(X1, b.x1), Y0 = std::min(Y0, b.y0), Y1 = std::max(Y1, b.y1);
  const double per = bins.px_per_mm > 0 ? 1.0 / bins.px_per_mm : 1.0;
  const char* unit = bins.px_per_mm > 0 ? "mm" : "px";
  plot::Map map;
  map.title = fmt::format("{}: concentration per bin ({}; grey: bin not used)", name, g.layout);
  map.x_label = fmt::format("x [{}]", unit);
  map.y_label = fmt::format("height above the lowest bin [{}]", unit);
  map.value_label = fmt::format("{} concentration (pixel fraction)", name);
  map.x0 = 0, map.x1 = (X1 - X0) * per, map.y0 = 0, map.y1 = (Y1 - Y0) * per;
  map.z.assign(g.cols, std::vector<double>(g.rows, std::numeric_limits<double>::quiet_NaN()));
  for (const auto& b : g.bins)
    if (b.used && b.classified > 0) map.z[b.col][g.rows - 1 - b.row] = b.counts[m] / b.classified;
  const double aspect = map.y1 > 0 ? map.x1 / map.y1 : 1.0;
  map.width = 900;
  map.height = static_cast<int>(std::clamp(900 / std::max(aspect, 1e-3) * 0.75 + 150, 300.0, 900.0));
  return map;
}

}  // namespace

void write_image_analysis(const std::filesystem::path& json_path, const ImageAnalysis& a,
                          const ImageAnalysisOptions& o) {
  const auto& mats = o.classify.materials;
  const auto dir = json_path.parent_path();
  const std::string stem = json_path.stem().string();
  if (!dir.empty()) std::filesystem::create_directories(dir);
  write_file_atomic(json_path, a.report.dump(2) + "\n");
  write_png(dir / (stem + "_indexed.png"), indexed_image(a.map, o.classify));

  std::ostringstream csv;
  csv << "bin,row,col,x0 [px],y0 [px],x1 [px],y1 [px],fill,used,particles";
  for (const auto& m : mats) csv << ",area_" << m.name << " [px^2]";
  for (const auto& m : mats) csv << ",C_" << m.name;
  csv << "\n";
  for (std::size_t k = 0; k < a.grid.bins.size(); ++k) {
    const auto& b = a.grid.bins[k];
    const double total = b.classified;
    csv << fmt::format("{},{},{},{:.2f},{:.2f},{:.2f},{:.2f},{:.4f},{},{}", k, b.row, b.col, b.x0, b.y0, b.x1, b.y1,
                       b.fill, b.used ? 1 : 0, std::isfinite(a.particles_per_bin[k]) ? fmt::format("{:.1f}", a.particles_per_bin[k]) : "");
    for (double n : b.counts) csv << "," << fmt::format("{:.2f}", n);
    for (double n : b.counts) csv << "," << (total > 0 ? fmt::format("{:.6f}", n / total) : "");
    csv << "\n";
  }
  write_file_atomic(dir / (stem + "_bins.csv"), csv.str());

  for (std::size_t i = 0; i < mats.size(); ++i)
    plot::write_png(dir / fmt::format("{}_map_{}.png", stem, mats[i].name), concentration_map(a.grid, i, mats[i].name, o.bins));
}

}  // namespace pb::imaging
