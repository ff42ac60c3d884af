// powderbench dem run SCENARIO — run a DEM scenario with outputs, or resume one.
#include <fmt/format.h>
#include <omp.h>

#include "commands.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/dem/run.hpp"

namespace pb::app {

void add_dem_command(CLI::App& app, Action& action) {
  struct Args {
    std::string scenario, out, resume;
    int threads = 0;
    bool no_progress = false;
  };
  auto a = std::make_shared<Args>();
  auto* dem = app.add_subcommand("dem", "Discrete Element Method engine");
  dem->require_subcommand(1);
  auto* run = dem->add_subcommand("run", "Run SCENARIO.yaml (schema: docs/dem.md); outputs CSV, VTK (.vtp/.pvd), "
                                         "checkpoint.bin and summary.json in the output folder");
  run->add_option("scenario", a->scenario, "Scenario file (YAML or JSON)");
  run->add_option("-o,--out", a->out, "Output folder (default: <scenario stem>_out)");
  run->add_option("--resume", a->resume, "Continue the run in this output folder from its checkpoint, bit for bit");
  run->add_option("--threads", a->threads, "OpenMP threads (default: the cores this process may use: affinity mask and cgroup CPU quota; OMP_NUM_THREADS overrides)")->check(CLI::Range(0, 1024));
  run->add_flag("--no-progress", a->no_progress, "No progress line");
  run->callback([&action, a] {
    action = [a] {
      if (a->threads > 0) omp_set_num_threads(a->threads);
      dem::RunOptions o;
      o.progress = !a->no_progress;
      o.threads = a->threads;
      if (!a->resume.empty()) {
        o.resume = true;
        o.out_dir = a->resume;
      } else {
        if (a->scenario.empty()) throw Error("dem run: give a SCENARIO file (or --resume DIR)");
        o.out_dir = a->out.empty() ? std::filesystem::path(a->scenario).stem().string() + "_out" : a->out;
      }
      const auto st = dem::run_scenario_file(a->scenario, o);
      log::info("dem: {} steps in {:.1f} s, {} inserted, {} lost; outputs in {}", st.steps, st.wall_seconds, st.inserted,
                st.lost, o.out_dir.string());
      return 0;
    };
  });
}

}  // namespace pb::app
