// powderbench image analyse IMAGE — pixel-bin segregation analysis of a rendered or
// photographed heap; powderbench image bins3d TABLE — the 3D bin analysis of the simulation.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "cli_values.hpp"
#include "commands.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/core/json_file.hpp"
#include "pb/core/log.hpp"
#include "pb/core/parse_numbers.hpp"
#include "pb/imaging/bins3d.hpp"
#include "pb/imaging/image_analysis.hpp"

namespace pb::app {
namespace {

/// "x,y;x,y;…" in pixels: a polygon (≥ 3 points) or a rectangle from two corners.
std::vector<Eigen::Vector2d> parse_roi(const std::string& text) {
  std::vector<Eigen::Vector2d> pts;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto semi = text.find(';', start);
    const auto v = parse_number_list(text.substr(start, semi == std::string::npos ? std::string::npos : semi - start),
                                 "--roi", 2);
    pts.emplace_back(v[0], v[1]);
    if (semi == std::string::npos) break;
    start = semi + 1;
  }
  if (pts.size() == 2)
    return {pts[0], {pts[1].x(), pts[0].y()}, pts[1], {pts[0].x(), pts[1].y()}};
  if (pts.size() < 3) throw Error("--roi: give two corners x0,y0;x1,y1 or a polygon of at least three x,y points");
  return pts;
}

void print_summary(const nlohmann::json& r) {
  for (const auto& [name, m] : r["materials"].items()) {
    const auto& s = m.contains("number") ? m["number"] : m;
    auto num = [](const nlohmann::json& v) { return v.is_null() ? std::string("n/a") : fmt::format("{:.4f}", v.get<double>()); };
    log::info("  {:<10} mean {:.4f}  CoV {}  CoV_r {}  S_n {}", name, s["mean"].get<double>(), num(s["cov"]),
              num(s["cov_r"]), num(s["s_n"]));
  }
}

}  // namespace

std::filesystem::path render_info_path(const std::filesystem::path& image);

void add_image_command(CLI::App& app, Action& action) {
  auto* image = app.add_subcommand("image", "Segregation analysis: pixel bins on an image, 3D bins on particle data");
  image->require_subcommand(1);

  struct Args {
    std::string image, colours, background, roi, mask, spheres, render_info, particle_mm, grid, out;
    std::string classify = "unmix";
    double px_per_mm = 0, bin_mm = 10, min_fill = 0.5, tolerance = 25, mix_gamma = 1.0;
    int draws = 100;
    std::uint64_t seed = 1;
  };
  auto a = std::make_shared<Args>();
  auto* an = image->add_subcommand(
      "analyse", "Classify pixels by colour, cut the powder into bins, report per-material concentration, CoV, "
                 "random-mixture CoV_r and S_n = CoV/CoV_r (JSON), plus _bins.csv, _indexed.png and _map_*.png");
  an->add_option("image", a->image, "PNG or JPEG (a `render` output or a laboratory photo)")->required();
  an->add_option("--px-per-mm", a->px_per_mm, "Image scale [px/mm] (default: from <image>.render.json)");
  an->add_option("--bin-mm", a->bin_mm, "Square bin side [mm], tiled from the top-left of the image/ROI")->capture_default_str();
  an->add_option("--grid", a->grid, "ROWSxCOLS equal bins over the powder region instead of square bins (e.g. 2x5)");
  an->add_option("--min-fill", a->min_fill, "Least powder-pixel fraction of a used bin")->capture_default_str();
  an->add_option("--colours", a->colours, "Reference colours NAME=#rrggbb|name,… (default: from <image>.render.json)");
  an->add_option("--background", a->background, "Background (non-powder) colour (default: render's, else #000000)");
  an->add_option("--classify", a->classify,
                 "unmix: a pixel is split into the fractions of the reference colours it mixes (grain edges in "
                 "blurred, chroma-subsampled photos); nearest: the whole pixel is the nearest reference colour")
      ->check(CLI::IsMember({"unmix", "nearest"}))
      ->capture_default_str();
  an->add_option("--mix-gamma", a->mix_gamma,
                 "unmix: colours mix as (sRGB/255)^G; 1 for images blurred, scaled or coded in their stored values "
                 "(image libraries, editors, renders), 2 for camera photos (lens blur in linear light, then JPEG)")
      ->check(CLI::Range(0.2, 5.0))
      ->capture_default_str();
  an->add_option("--tolerance", a->tolerance,
                 "Largest CIE76 ΔE*ab to the nearest reference colour (unmix: to the fitted mix); beyond: unclassified")
      ->capture_default_str();
  an->add_option("--roi", a->roi, "Region of interest in pixels: x0,y0;x1,y1 (rectangle) or a polygon x,y;x,y;x,y;…");
  an->add_option("--mask", a->mask, "Mask image of the same size; black pixels are not powder");
  an->add_option("--spheres", a->spheres, "The rendered sphere table: exact particle counts per bin for CoV_r and the "
                                          "label-permutation reference (needs the render's .render.json)");
  an->add_option("--render-info", a->render_info, "The render's mapping (default: <image stem>.render.json)");
  an->add_option("--particle-mm", a->particle_mm,
                 "Photos: particle diameter [mm], one value or NAME=d,… — particles per bin estimated from pixel area");
  an->add_option("--draws", a->draws, "Random-mixture draws for CoV_r")->capture_default_str();
  an->add_option("--seed", a->seed, "Random seed")->capture_default_str();
  an->add_option("-o,--output", a->out, "Output JSON (default: <image stem>_analysis.json)");
  an->callback([&action, a] {
    action = [a] {
      using namespace pb::imaging;
      const Image img = read_image(a->image);
      const auto info_path = a->render_info.empty() ? render_info_path(a->image) : std::filesystem::path(a->render_info);
      RenderInfo info;
      if (std::filesystem::exists(info_path)) info = read_render_info(info_path);
      else if (!a->render_info.empty()) throw Error(fmt::format("--render-info: {}: no such file", info_path.string()));
      ImageAnalysisOptions o;
      if (!a->colours.empty()) o.classify.materials = parse_palette(a->colours, "--colours");
      else if (!info.colours.empty()) o.classify.materials = info.colours;
      else throw Error("image analyse: give --colours NAME=colour,… (no render description beside the image)");
      o.classify.background = !a->background.empty() ? parse_colour(a->background, "--background")
                                                     : info.background.value_or(Rgb{0, 0, 0});
      require(a->tolerance > 0 && std::isfinite(a->tolerance), "--tolerance: must be a positive ΔE");
      o.classify.tolerance = a->tolerance;
      o.classify.method = parse_classification(a->classify, "--classify");
      o.classify.mix_gamma = a->mix_gamma;
      if (!a->roi.empty()) o.classify.roi = parse_roi(a->roi);
      if (!a->mask.empty()) o.classify.mask = read_image(a->mask);
      o.bins.px_per_mm = a->px_per_mm > 0 ? a->px_per_mm : info.px_per_mm;
      if (a->grid.empty() && !(o.bins.px_per_mm > 0))
        throw Error("image analyse: give --px-per-mm (the image's scale) or --grid ROWSxCOLS");
      o.bins.bin_mm = a->bin_mm;
      o.bins.min_fill = a->min_fill;
      if (!a->grid.empty()) o.bins.grid = parse_grid(a->grid, "--grid");
      o.draws = a->draws;
      o.seed = a->seed;
      SphereTable table;
      if (!a->spheres.empty()) {
        if (!info.mapping)
          throw Error(fmt::format("--spheres: needs the render description {} (written by `powderbench render`)",
                                  info_path.string()));
        table = read_sphere_table(a->spheres);
        o.spheres = &table;
        o.mapping = info.mapping;
        if (!o.mapping->slab)
          log::warn("image analyse: the render had no --slab, so N per bin counts every particle behind the bin, not "
                    "only the visible ones; render with --slab 0:2mm for the front-layer analysis");
        if (o.mapping->width != img.width || o.mapping->height != img.height)
          throw Error(fmt::format("--spheres: {} describes a {}×{} image but {} is {}×{}", info_path.string(),
                                  o.mapping->width, o.mapping->height, a->image, img.width, img.height));
      }
      if (!a->particle_mm.empty()) o.particle_mm = parse_named_values(a->particle_mm, "--particle-mm");
      const std::filesystem::path out =
          a->out.empty() ? std::filesystem::path(a->image).parent_path() / (std::filesystem::path(a->image).stem().string() + "_analysis.json")
                         : std::filesystem::path(a->out);
      require_output_folder(out);
      ImageAnalysis res = analyse_image(img, o);
      res.report["image"] = a->image;
      const auto& report = res.report;
      write_image_analysis(out, res, o);
      log::info("image analyse: {} bins used, {} dropped ({}); {}", report["bins_used"].get<long>(),
                report["bins_dropped"].get<long>(), report["layout"].get<std::string>(), out.string());
      print_summary(report);
      return 0;
    };
  });

  struct Args3 {
    std::string table, bins = "10x1x10", region, density, out;
    int layers = 0, min_particles = 10, draws = 100;
    std::uint64_t seed = 1;
  };
  auto b = std::make_shared<Args3>();
  auto* b3 = image->add_subcommand(
      "bins3d", "3D bin analysis of particle data: number and mass fractions per bin, CoV overall and per depth layer, "
                "CoV_r (binomial and label permutation), S_n, Lacey, Ashton, Poole, GMMI (JSON)");
  b3->add_option("table", b->table, "particles_*.csv (uses mass) or spheres_*.csv (grouped by particle)")->required();
  b3->add_option("--bins", b->bins, "NXxNYxNZ bins across x (width), y (depth), z (height)")->capture_default_str();
  b3->add_option("--layers", b->layers, "K slabs across the depth (sets NY = K; CoV per layer)")->check(CLI::Range(1, 1000));
  b3->add_option("--region", b->region, "Box xmin,ymin,zmin,xmax,ymax,zmax [mm] (default: the particle centres' box)");
  b3->add_option("--min-particles", b->min_particles, "Bins with fewer particles are not used")->capture_default_str();
  b3->add_option("--density", b->density, "Spheres table: density [kg/m³] per material NAME=rho,… for mass fractions");
  b3->add_option("--draws", b->draws, "Random draws for CoV_r")->capture_default_str();
  b3->add_option("--seed", b->seed, "Random seed")->capture_default_str();
  b3->add_option("-o,--output", b->out, "Output JSON (default: <table stem>_bins3d.json)");
  b3->callback([&action, b] {
    action = [b] {
      using namespace pb::imaging;
      Bins3dOptions o;
      o.bins = parse_bins3(b->bins, "--bins");
      if (b->layers > 0) o.bins[1] = b->layers;
      if (!b->region.empty()) o.region = parse_region_mm(b->region, "--region");
      require(b->min_particles >= 1, "--min-particles: must be at least 1");
      o.min_particles = b->min_particles;
      o.draws = b->draws;
      o.seed = b->seed;
      std::vector<std::pair<std::string, double>> densities;
      if (!b->density.empty()) densities = parse_named_values(b->density, "--density");
      const ParticleSet set = read_particles(b->table, densities);
      auto report = analyse_bins3d(set, o);
      report["table"] = b->table;
      const std::filesystem::path out =
          b->out.empty() ? std::filesystem::path(b->table).parent_path() / (std::filesystem::path(b->table).stem().string() + "_bins3d.json")
                         : std::filesystem::path(b->out);
      write_bins3d(out, report);
      log::info("image bins3d: {} particles, {} of {} bins used; {}", set.particles.size(), report["bins_used"].get<long>(),
                report["bins_total"].get<long>(), out.string());
      print_summary(report);
      return 0;
    };
  });
}

}  // namespace pb::app
