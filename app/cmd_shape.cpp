// powderbench shape MESH — sphere clump by medial-axis filling.
#include <fmt/format.h>

#include <memory>
#include <regex>
#include <sstream>

#include "commands.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/core/units.hpp"
#include "pb/shapegen/clump_builder.hpp"
#include "pb/shapegen/clump_io.hpp"
#include "pb/shapegen/sweep_report.hpp"
#include "pb/shapegen/mesh_io.hpp"

namespace pb::app {
namespace {
using namespace pb::shapegen;

struct ShapeArgs {
  std::string mesh;
  std::string output;
  int spheres = 10;
  double target_iou = 0.0;
  std::string sweep;
  int max_spheres = 64;
  std::string units = "mm";
  std::string frame = "principal";
  std::vector<std::string> exports;
  double density = 1000;
  bool repair = false;
  bool no_volume_match = false;
  bool no_refine = false;
  bool no_self_check = false;
  ClumpOptions clump;
};

std::pair<int, int> parse_sweep(const std::string& s) {
  std::smatch m;
  static const std::regex re(R"(^\s*(\d+)\s*\.\.\s*(\d+)\s*$)");
  if (!std::regex_match(s, m, re))
    throw Error(fmt::format("shape: --sweep '{}' must look like A..B (e.g. 1..30)", s));
  const int a = std::stoi(m[1]), b = std::stoi(m[2]);
  if (a < 1 || b < a || b > 1000)
    throw Error(fmt::format("shape: --sweep '{}' needs 1 <= A <= B <= 1000", s));
  return {a, b};
}

void print_row(const Clump& c) {
  const auto& q = c.quality;
  fmt::print("{:>4} {:>8.4f} {:>8.4f} {:>9.2e} {:>9.4f} {:>9.4f} {:>9.4f} {:>7.2f}\n", c.spheres.size(), q.iou,
             q.volume_ratio, q.centroid_offset, q.surface_distance_mean, q.surface_distance_max,
             q.inertia_error, c.seconds);
}

void print_header() {
  fmt::print("{:>4} {:>8} {:>8} {:>9} {:>9} {:>9} {:>9} {:>7}\n", "N", "IoU", "V_ratio", "com_off",
             "sd_mean", "sd_max", "I_err", "s");
}

int run_shape(const ShapeArgs& a) {
  MeshLoadOptions load;
  load.metres_per_unit = length_unit_to_metres(a.units, "shape: --units");
  load.repair = a.repair;
  load.check_self_intersection = !a.no_self_check;
  OutputFrame frame = OutputFrame::principal;
  if (a.frame == "mesh") frame = OutputFrame::mesh;
  else if (a.frame != "principal")
    throw Error(fmt::format("shape: --frame '{}' must be principal or mesh", a.frame));
  std::vector<ExportFormat> exports;
  for (const auto& e : a.exports) exports.push_back(parse_export_format(e));
  std::filesystem::path out = a.output;
  if (out.empty()) out = std::filesystem::path(a.mesh).stem().string() + ".clump.json";
  require_output_folder(out);  // before the clump, not after it

  ClumpOptions opts = a.clump;
  opts.match_volume = !a.no_volume_match;
  opts.refine = !a.no_refine;
  opts.check();

  MeshReport report;
  const TriMesh mesh = load_mesh(a.mesh, load, &report);
  log::info("shape: '{}': {} triangles, {} vertices", a.mesh, mesh.faces.size(), mesh.vertices.size());
  ClumpBuilder builder(mesh, opts);
  log::info("shape: volume {:.4g} m^3, d_v {:.4g} mm, {} medial candidates", builder.mesh_properties().volume,
            builder.equivalent_diameter() * 1e3, builder.candidate_count());

  ClumpRecord rec;
  rec.source = a.mesh;
  rec.units = a.units;
  rec.mesh_report = report;
  rec.mesh = builder.mesh_properties();
  rec.mesh_triangles = static_cast<int>(mesh.faces.size());
  rec.frame = frame;

  if (!a.sweep.empty()) {
    const auto [lo, hi] = parse_sweep(a.sweep);
    nlohmann::json rows = nlohmann::json::array();
    std::vector<Clump> clumps;
    print_header();
    for (int n = lo; n <= hi; ++n) {
      rec.clump = builder.build(n);
      clumps.push_back(rec.clump);
      print_row(rec.clump);
      auto j = clump_to_json(rec);
      rows.push_back({{"n_spheres", n}, {"quality", j["quality"]}, {"clump", j["clump"]},
                      {"spheres", j["spheres"]}, {"seconds", rec.clump.seconds}});
    }
    nlohmann::json doc = clump_to_json(rec);  // the last (largest N) clump, plus all rows
    doc["sweep"] = rows;
    write_file_atomic(out, doc.dump(2) + "\n");
    write_sweep_report(out, clumps);
  } else {
    if (a.target_iou > 0.0) rec.clump = builder.build_for_iou(a.target_iou, a.max_spheres);
    else rec.clump = builder.build(a.spheres);
    print_header();
    print_row(rec.clump);
    nlohmann::json doc = clump_to_json(rec);
    if (a.target_iou > 0.0) doc["target_iou"] = a.target_iou;
    write_file_atomic(out, doc.dump(2) + "\n");
  }
  const auto spheres = spheres_in_output_frame(rec);
  for (auto e : exports) {
    const auto path = export_path(out, e);
    write_export(path, e, spheres, a.density, a.mesh);
    log::info("shape: wrote {}", path.string());
  }
  log::info("shape: wrote {}", out.string());
  return 0;
}

}  // namespace

void add_shape_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<ShapeArgs>();
  auto* cmd = app.add_subcommand("shape", "Turn a closed grain mesh (STL) into a sphere clump by medial-axis filling");
  cmd->add_option("mesh", args->mesh, "Input mesh: STL (ascii or binary), OBJ, PLY or OFF")->required();
  cmd->add_option("-o,--output", args->output, "Output CLUMP.json (default: <mesh stem>.clump.json); exports go next to it");
  auto* n = cmd->add_option("-n,--spheres", args->spheres, "Number of spheres N")->check(CLI::Range(1, 1000));
  auto* t = cmd->add_option("--target-iou", args->target_iou, "Fewest spheres whose IoU reaches X (0<X<1)")
                ->check(CLI::Range(0.0, 1.0));
  auto* s = cmd->add_option("--sweep", args->sweep, "One quality row per N in A..B (sensitivity studies)");
  n->excludes(t)->excludes(s);
  t->excludes(s);
  cmd->add_option("--max-spheres", args->max_spheres, "Upper limit of N for --target-iou")->capture_default_str();
  cmd->add_option("--units", args->units, "Length unit of the mesh (STL has none)")
      ->check(CLI::IsMember({"m", "mm", "um"}))
      ->capture_default_str();
  cmd->add_option("--frame", args->frame, "Frame of the output spheres: principal (body axes, centroid at 0) or mesh")
      ->check(CLI::IsMember({"principal", "mesh"}))
      ->capture_default_str();
  cmd->add_option("--export", args->exports, "Extra outputs, comma separated")
      ->check(CLI::IsMember({"csv", "liggghts", "yade", "edem", "vtk"}))
      ->delimiter(',');
  cmd->add_option("--density", args->density,
                  "Particle density [kg/m^3] for the mass and inertia in the LIGGGHTS template (--export liggghts)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--repair", args->repair, "Fill holes and drop degenerate faces instead of failing");
  cmd->add_flag("--no-volume-match", args->no_volume_match, "Do not scale/translate to the mesh volume and centre of mass");
  cmd->add_flag("--no-refine", args->no_refine, "Skip the NLopt refinement (inscribed greedy medial balls only)");
  cmd->add_flag("--no-self-check", args->no_self_check, "Skip the self-intersection check");
  cmd->add_option("--samples", args->clump.surface_samples, "Surface samples for the medial axis")->capture_default_str();
  cmd->add_option("--grid", args->clump.grid_cells, "Optimisation grid: cells along the longest axis")->capture_default_str();
  cmd->add_option("--quality-grid", args->clump.quality_cells, "IoU grid: cells along the longest axis")->capture_default_str();
  cmd->add_option("--evaluations", args->clump.max_evaluations, "NLopt evaluations per refinement")->capture_default_str();
  cmd->add_option("--seed", args->clump.seed, "Random seed of the surface sampling")->capture_default_str();
  cmd->callback([&action, args] { action = [args] { return run_shape(*args); }; });
}

}  // namespace pb::app
