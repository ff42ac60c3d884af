// powderbench heap|pack|drop|discharge|vibrate|drum CONFIG — the virtual lab tests; and
// powderbench geometry — the heap box and funnel as STL.
#include <fmt/format.h>

#include "cli_values.hpp"
#include "commands.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/core/mesh_file.hpp"
#include "pb/lab/lab_geometry.hpp"
#include "pb/lab/lab_tests.hpp"

namespace pb::app {
namespace {

const char* describe(const std::string& kind) {
  if (kind == "heap")
    return "Pour through the funnel into the thin Perspex box; angle of repose (study method: 10-90 % of each slope; "
           "and a line fit with R²), heap height, mass, bulk density, funnel discharge time, outlet mass fractions";
  if (kind == "pack") return "Pour into a cylinder; bulk density and solid fraction in a core region and over the filled volume";
  if (kind == "drop") return "Drop one particle on a plate; measured restitution (rebound/impact speed) and rebound height";
  if (kind == "discharge") return "Fill the funnel behind a gate, open it; discharge time and mass flow rate";
  if (kind == "drum")
    return "Fill a horizontal drum while still, then turn it at rpm; the dynamic angle of repose of the free surface in "
           "steady rotation and each material's radial and axial segregation per sample";
  return "Continue from a heap state with sinusoidal vibration of the box; snapshots at given times";
}

}  // namespace

namespace {

/// `PATH=VALUE` of --set: a number where it parses, else text (a clump file).
lab::ParameterSet parse_sets(const std::vector<std::string>& sets) {
  lab::ParameterSet p;
  for (const auto& s : sets) {
    const auto sw = lab::parse_sweep(s);
    if (sw.values.size() != 1) throw Error(fmt::format("--set: '{}': give one value (use --sweep for several)", s));
    p.set(sw.path, sw.values.front());
  }
  return p;
}

void print_sweep(const nlohmann::json& sw) {
  for (const auto& row : sw["runs"]) {
    const auto& res = row["result"].contains("mean") ? row["result"]["mean"] : row["result"];
    std::string line = "  " + row["parameters"].dump();
    for (const char* key : {"angle_of_repose_deg", "angle_of_repose_fit_deg", "bulk_density", "solid_fraction_core",
                            "restitution", "discharge_time", "dynamic_angle_deg"})
      if (res.contains(key) && res[key].is_number()) line += fmt::format("  {} {:.4g}", key, res[key].get<double>());
    log::info("{}", line);
  }
}

}  // namespace

void add_lab_commands(CLI::App& app, Action& action) {
  for (const auto& kind : lab::lab_test_names()) {
    struct Args {
      std::string config, out;
      int replicates = 1, threads = 0;
      long seed_offset = 0;
      bool no_progress = false, resume = false;
      double checkpoint_every = 0.05;
      std::vector<std::string> sweeps, sets;
    };
    auto a = std::make_shared<Args>();
    auto* cmd = app.add_subcommand(kind, std::string(describe(kind)) + ". Writes " + kind +
                                             ".json and the final DEM state (CSV, VTK) in the output folder; config keys: "
                                             "docs/validation.md");
    cmd->add_option("config", a->config, "Lab config (a scenario file with a '" + kind + ":' section)")->required();
    cmd->add_option("-o,--out", a->out, "Output folder (default: <config stem>_" + kind + ")");
    cmd->add_option("--replicates", a->replicates, "Run K seeds (seed, seed+1, …): mean ± std of every number")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    cmd->add_option("--seed-offset", a->seed_offset, "Added to the config's seed")->check(CLI::NonNegativeNumber)->capture_default_str();
    cmd->add_option("--threads", a->threads, "OpenMP threads (default: the cores this process may use: affinity mask and cgroup CPU quota; OMP_NUM_THREADS overrides)")->check(CLI::Range(0, 1024));
    cmd->add_flag("--no-progress", a->no_progress, "No progress line");
    if (kind == "heap" || kind == "pack" || kind == "drum") {
      cmd->add_flag("--resume", a->resume, "Continue the run in the output folder from its checkpoint, bit for bit "
                                          "(same CONFIG; max_time may be raised)");
      cmd->add_option("--checkpoint-every", a->checkpoint_every, "Checkpoint interval [s of simulated time]; 0: off")
          ->check(CLI::NonNegativeNumber)
          ->capture_default_str();
    }
    const std::string paths = "interactions[A,B].friction|restitution|rolling_friction|surface_energy (A or B may be *; "
                              "interactions[*]: every pair), materials.M.density|shear_modulus|poisson, "
                              "shapes.S.scale|clump (a clump file; sweep.json#N: the N-sphere row of a `shape --sweep` output), "
                              "seed, or " + kind + ".KEY.SUB (this test's section, e.g. heap.funnel.outlet_diameter)";
    cmd->add_option("--set", a->sets, "Override PATH=VALUE before the run (repeatable); PATH: " + paths);
    cmd->add_option("--sweep", a->sweeps,
                    "Sweep PATH=v1,v2,… (repeatable: several form a grid), one run (with its replicates) per point in "
                    "<out>/sweep_K, summary in <out>/" + kind + "_sweep.json and .csv; PATH as for --set");
    cmd->callback([&action, a, kind] {
      action = [a, kind] {
        lab::RunControl rc;
        rc.out_dir = a->out.empty() ? std::filesystem::path(a->config).stem().string() + "_" + kind : a->out;
        if (!a->no_progress) rc.progress = lab::progress_printer();
        rc.threads = a->threads;
        rc.resume = a->resume;
        rc.checkpoint_every = a->checkpoint_every;
        if (rc.resume && (a->replicates > 1 || !a->sweeps.empty())) throw Error(kind + ": --resume resumes one run (no --replicates/--sweep)");
        const lab::LabConfig config = lab::load_lab_config(a->config, kind);
        lab::ParameterSet params = parse_sets(a->sets);
        if (a->seed_offset != 0) params.set("seed", static_cast<double>(config.scenario.seed + a->seed_offset));
        if (!a->sweeps.empty()) {
          std::vector<lab::Sweep> sweeps;
          for (const auto& s : a->sweeps) sweeps.push_back(lab::parse_sweep(s));
          print_sweep(lab::run_lab_sweep(config, sweeps, params, a->replicates, rc));
          return 0;
        }
        lab::check_parameters(config, params);
        const auto r = lab::run_lab_replicates(config, params, a->replicates, rc);
        if (a->replicates > 1) {
          log::info("{}: {} replicates; summary in {}", kind, a->replicates, (*rc.out_dir / (kind + "_replicates.json")).string());
          for (const char* key : {"angle_of_repose_deg", "bulk_density", "bulk_density_core", "restitution",
                                  "discharge_time", "mass_flow_rate", "dynamic_angle_deg"})
            if (r["mean"].contains(key))
              log::info("  {:<22} {:.4g} ± {:.2g}", key, r["mean"][key].get<double>(), r["std"][key].get<double>());
        }
        return 0;
      };
    });
  }

  struct MeasureArgs {
    std::string spheres, out;
    double width_mm = 191, column_mm = 0, z_max_mm = 1e9, radius_mm = 0, x0_mm = 0, y0_mm = 0, margin_mm = 0;
  };
  auto m = std::make_shared<MeasureArgs>();
  auto* measure = app.add_subcommand("measure", "Lab measurements on an existing sphere table (ours or another code's)");
  measure->require_subcommand(1);
  auto* mh = measure->add_subcommand("heap", "Angle of repose (study method and line fit) and height of a heap in a box "
                                             "spanning x = 0 … width, floor at z = 0");
  auto* mp = measure->add_subcommand("pack", "Solid fraction in the core of a vertical cylinder and over the filled volume");
  for (auto* sub : {mh, mp}) {
    sub->add_option("spheres", m->spheres, "CSV with columns x,y,z,r (m), e.g. spheres_final.csv")->required();
    sub->add_option("-o,--output", m->out, "Write the JSON here (default: print it)");
  }
  mh->add_option("--width-mm", m->width_mm, "Box width (x)")->capture_default_str();
  mh->add_option("--column-mm", m->column_mm, "Profile column width (default: 2 largest diameters)");
  mh->add_option("--z-max-mm", m->z_max_mm, "Ignore spheres above (e.g. still in the funnel)");
  mp->add_option("--radius-mm", m->radius_mm, "Cylinder radius")->required()->check(CLI::PositiveNumber);
  mp->add_option("--x0-mm", m->x0_mm, "Cylinder axis x")->capture_default_str();
  mp->add_option("--y0-mm", m->y0_mm, "Cylinder axis y")->capture_default_str();
  mp->add_option("--margin-mm", m->margin_mm, "Core margin from wall, floor and surface (default: 3 largest diameters)");
  auto emit = [m](const nlohmann::json& j) {
    if (m->out.empty()) fmt::print("{}\n", j.dump(2));
    else write_file_atomic(m->out, j.dump(2) + "\n");
    return 0;
  };
  mh->callback([&action, m, emit] {
    action = [m, emit] {
      return emit(lab::measure_heap_file(m->spheres, m->width_mm * 1e-3, m->column_mm * 1e-3, m->z_max_mm * 1e-3));
    };
  });
  mp->callback([&action, m, emit] {
    action = [m, emit] {
      return emit(lab::measure_pack_file(m->spheres, m->radius_mm * 1e-3, m->x0_mm * 1e-3, m->y0_mm * 1e-3,
                                              m->margin_mm * 1e-3));
    };
  });

  struct GeoArgs {
    std::string out = "geometry";
    double outlet_mm = 10, top_mm = 75, half_angle = 30, stem_mm = 20, outlet_height_mm = 200;
    double width_mm = 191, depth_mm = 16, height_mm = 200;
  };
  auto g = std::make_shared<GeoArgs>();
  auto* geo = app.add_subcommand("geometry", "Write the heap box (open top) and the funnel as binary STL in mm");
  geo->add_option("-o,--out", g->out, "Output folder")->capture_default_str();
  geo->add_option("--width-mm", g->width_mm, "Box width (x)")->capture_default_str();
  geo->add_option("--depth-mm", g->depth_mm, "Box depth (y)")->capture_default_str();
  geo->add_option("--height-mm", g->height_mm, "Box height (z)")->capture_default_str();
  geo->add_option("--outlet-mm", g->outlet_mm, "Funnel stem bore")->capture_default_str();
  geo->add_option("--top-mm", g->top_mm, "Funnel mouth diameter")->capture_default_str();
  geo->add_option("--half-angle", g->half_angle, "Funnel cone half-angle [deg]")->capture_default_str();
  geo->add_option("--stem-mm", g->stem_mm, "Funnel stem length")->capture_default_str();
  geo->add_option("--outlet-height-mm", g->outlet_height_mm, "Stem exit above the box floor")->capture_default_str();
  geo->callback([&action, g] {
    action = [g] {
      for (double v : {g->width_mm, g->depth_mm, g->height_mm, g->outlet_mm, g->top_mm, g->half_angle, g->outlet_height_mm})
        require(v > 0 && std::isfinite(v), "geometry: every size must be positive");
      require(g->outlet_mm < g->top_mm, "geometry: --outlet-mm must be smaller than --top-mm");
      lab::BoxSpec b{g->width_mm * 1e-3, g->depth_mm * 1e-3, g->height_mm * 1e-3};
      lab::FunnelSpec f;
      f.top_diameter = g->top_mm * 1e-3;
      f.outlet_diameter = g->outlet_mm * 1e-3;
      f.half_angle_deg = g->half_angle;
      f.stem_length = g->stem_mm * 1e-3;
      f.outlet_height = g->outlet_height_mm * 1e-3;
      f.axis = {0.5 * b.width, 0.5 * b.depth};
      std::filesystem::create_directories(g->out);
      write_stl_binary(std::filesystem::path(g->out) / "heap_box.stl", lab::open_box_mesh(b), 1e-3);
      write_stl_binary(std::filesystem::path(g->out) / "funnel.stl", lab::funnel_mesh(f), 1e-3);
      log::info("geometry: heap_box.stl and funnel.stl (mm) in {}; funnel cone height {:.1f} mm, top at {:.1f} mm", g->out,
                f.cone_height() * 1e3, f.top_z() * 1e3);
      return 0;
    };
  });
}

}  // namespace pb::app
