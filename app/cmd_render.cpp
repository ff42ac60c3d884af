// powderbench render SPHERES.csv — off-screen orthographic image of the element spheres.
#include <fmt/format.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "cli_values.hpp"
#include "commands.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/imaging/render.hpp"
#include "pb/imaging/sphere_table.hpp"

namespace pb::app {

std::filesystem::path render_info_path(const std::filesystem::path& image) {
  return image.parent_path() / (image.stem().string() + ".render.json");
}

void add_render_command(CLI::App& app, Action& action) {
  struct Args {
    std::string spheres, view = "front", region, slab, mode = "id", colours, background = "#000000", out;
    double px_per_mm = 0;
    int width = 0, height = 0;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "render", "Render an element-sphere table (spheres_*.csv from `dem run`) off-screen to PNG, orthographic, "
                "looking through the box wall; also writes <out>.render.json (the pixel mapping `image analyse` uses)");
  cmd->add_option("spheres", a->spheres, "Element-sphere CSV: particle,material,x,y,z,r (m)")->required();
  cmd->add_option("--view", a->view,
                  "front (along +y from y_min: right = +x, up = +z), back (along -y from y_max: right = -x), "
                  "or a view direction dx,dy,dz")
      ->capture_default_str();
  cmd->add_option("--px-per-mm", a->px_per_mm, "Scale [pixels per mm]; or give --width and --height to fit");
  cmd->add_option("--width", a->width, "Image width [px]")->check(CLI::Range(1, 16384));
  cmd->add_option("--height", a->height, "Image height [px]")->check(CLI::Range(1, 16384));
  cmd->add_option("--region", a->region,
                  "Box xmin,ymin,zmin,xmax,ymax,zmax [mm]: the window, the viewed wall and the spheres kept "
                  "(default: the spheres' bounding box plus a 2 % margin)");
  cmd->add_option("--slab", a->slab, "Depth slab FROM:TO [mm] from the viewed wall, e.g. 0:2mm (spheres intersecting it)");
  cmd->add_option("--mode", a->mode, "id (flat exact material colours, one class per pixel) or shaded (lit)")
      ->check(CLI::IsMember({"id", "shaded"}))
      ->capture_default_str();
  cmd->add_option("--colours", a->colours, "Material colours NAME=#rrggbb or NAME=colour name, comma separated");
  cmd->add_option("--background", a->background, "Background colour")->capture_default_str();
  cmd->add_option("-o,--output", a->out, "Output PNG")->required();
  cmd->callback([&action, a] {
    action = [a] {
      using namespace pb::imaging;
      RenderOptions o;
      o.view = a->view;
      require(a->px_per_mm >= 0 && std::isfinite(a->px_per_mm), "--px-per-mm: must be positive");
      o.px_per_m = a->px_per_mm * 1e3;
      o.width = a->width;
      o.height = a->height;
      if (!a->region.empty()) o.region = parse_region_mm(a->region, "--region");
      if (!a->slab.empty()) o.slab = parse_slab_mm(a->slab, "--slab");
      o.mode = a->mode == "shaded" ? RenderMode::shaded : RenderMode::id;
      if (!a->colours.empty()) o.colours = parse_palette(a->colours, "--colours");
      o.background = parse_colour(a->background, "--background");
      const auto t0 = std::chrono::steady_clock::now();
      require_output_folder(a->out);
      const SphereTable table = read_sphere_table(a->spheres);
      for (const auto& c : o.colours)
        if (table.material_index(c.name) < 0)
          log::warn("render: --colours names '{}', which is not a material of {}", c.name, a->spheres);
      const RenderResult r = render_spheres(table, o);
      write_png(a->out, r.image);
      write_file_atomic(render_info_path(a->out), render_info_json(r, o, a->spheres).dump(2) + "\n");
      const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      log::info("render: {} spheres → {} ({}×{} px, {:.3g} px/mm) in {:.2f} s (GL {:.2f} s)", r.spheres_drawn, a->out,
                r.image.width, r.image.height, r.mapping.px_per_m * 1e-3, total, r.gl_seconds);
      return 0;
    };
  });
}

}  // namespace pb::app
