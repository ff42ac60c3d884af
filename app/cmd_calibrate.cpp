// powderbench calibrate CONFIG -o DIR — NLopt calibration against lab measurements; and
// powderbench calibrate cohesion — the Cohesion number and its surface-energy scalings.
#include <fmt/format.h>


#include "commands.hpp"
#include "pb/calibrate/calibration.hpp"
#include "pb/calibrate/cohesion.hpp"
#include "pb/calibrate/mpi_farm.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/core/threads.hpp"

namespace pb::app {

void add_calibrate_command(CLI::App& app, Action& action) {
  struct Args {
    std::string config, out;
    bool resume = false, dry_run = false, no_progress = false;
    int jobs = 1, threads = 1;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("calibrate", "Find DEM parameters (friction, rolling friction, restitution, density, "
                                              "surface energy, …) that make simulated lab tests match measured ones: "
                                              "strategy surrogate (Latin hypercube, Gaussian processes, NLopt) or direct "
                                              "(an NLopt algorithm); config keys: docs/calibration.md");
  cmd->add_option("config", a->config, "Calibration config (a 'calibrate:' section)");
  std::string choices =
      "\nConfig choices (docs/calibration.md):\n  method.strategy: surrogate (default), direct\n"
      "  method.algorithm: LN_BOBYQA (default), LN_COBYLA, LN_SBPLX, LN_NELDERMEAD, GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, "
      "G_MLSL_LDS (with method.local_algorithm)\n  targets[].quantity, by test:\n";
  for (const char* test : {"heap", "pack", "drop", "discharge", "drum"}) {
    std::string q;
    for (const auto& info : calibrate::quantities_of(test)) q += (q.empty() ? "" : ", ") + info.name + " [" + info.unit + "]";
    choices += fmt::format("    {}: {}\n", test, q);
  }
  choices += "  parameters[].path: any ParameterSet key path (see `powderbench heap --help`, --set)\n";
  cmd->footer(choices);
  cmd->add_option("-o,--out", a->out, "Output folder: history.jsonl, calibration.json, runs/ (default: <config stem>_calibration)");
  cmd->add_flag("--resume", a->resume, "Reuse the evaluations in the output folder's history.jsonl (and an interrupted "
                                       "run's checkpoint); the final history equals an uninterrupted one");
  cmd->add_option("--jobs", a->jobs, "Points evaluated at once (the initial design); the history does not depend on it")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "OpenMP threads per DEM run (jobs × threads should not exceed the cores)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  cmd->add_flag("--dry-run", a->dry_run, "Check the config and every experiment's parameter paths, run nothing");
  cmd->add_flag("--no-progress", a->no_progress, "No progress lines");
  cmd->callback([&action, a, cmd] {
    if (cmd->got_subcommand("cohesion")) return;
    action = [a] {
      if (a->config.empty()) throw Error("calibrate: give a CONFIG (or the subcommand cohesion)");
      const auto cfg = calibrate::read_calibration_config(a->config);
      calibrate::check_calibration(cfg);
      const int cores = available_cores();
      if (a->jobs * a->threads > cores)
        log::warn("calibrate: --jobs {} × --threads {} exceeds the {} cores: runs will slow each other down", a->jobs,
                  a->threads, cores);
      if (a->dry_run) {
        log::info("calibrate: {} experiment(s), {} parameter(s): the config and its paths are valid", cfg.experiments.size(),
                  cfg.parameters.size());
        return 0;
      }
      calibrate::CalibrationOptions o;
      o.out_dir = a->out.empty() ? std::filesystem::path(a->config).stem().string() + "_calibration" : a->out;
      o.resume = a->resume;
      o.jobs = a->jobs;
      o.progress = !a->no_progress;
      if (!o.resume && std::filesystem::exists(*o.out_dir / "history.jsonl"))
        throw Error(fmt::format("calibrate: {} already has a history.jsonl: give --resume to continue it, or another -o",
                                o.out_dir->string()));
      // Under mpirun (a PB_WITH_MPI build) rank 0 drives and the other ranks evaluate.
      int argc = 0;
      char** argv = nullptr;
      const auto local = calibrate::lab_evaluator(cfg, *o.out_dir / "runs", a->threads);
      return calibrate::run_with_mpi(argc, argv, local, [&](const calibrate::Evaluator& evaluate, int workers) {
        if (workers > 1) o.jobs = workers;
        const auto r = calibrate::calibrate(cfg, evaluate, o);
        const auto j = calibrate::to_json(r, cfg);
        if (r.best >= 0) {
          log::info("calibrate: best of {} evaluations: evaluation {} (objective {:.4g}){}", r.history.size(),
                    j["best_evaluation"].get<int>(), j["objective"].get<double>(), r.converged ? ", every target within the stop band" : "");
          for (const auto& [path, p] : j["parameters"].items()) log::info("  {} = {:.5g}", path, p["value"].get<double>());
          for (const auto& t : j["targets"])
            log::info("  {} {}: {:.4g} ± {:.2g} (target {:.4g} ± {:.2g})", t["test"].get<std::string>(),
                      t["quantity"].get<std::string>(), t["verified"].get<double>(), t["spread"].get<double>(),
                      t["target"].get<double>(), t["sigma"].get<double>());
        }
        for (const auto& w : r.warnings) log::warn("calibrate: {}", w);
        log::info("calibrate: history.jsonl and calibration.json in {}", o.out_dir->string());
        return 0;
      });
    };
  });

  struct CohArgs {
    double gamma = 0, youngs = 0, poisson = 0.25, e_star = 0, radius = 0, r_star = 0, density = 0;
    double to_youngs = 0, to_r_star = 0;
  };
  auto c = std::make_shared<CohArgs>();
  auto* coh = cmd->add_subcommand("cohesion", "The Cohesion number Coh = (Γ⁵/(E*² R*⁸))^{1/3}/(ρg) (thesis eq. 3.32) of two "
                                              "equal spheres, and Γ scaled at constant Coh to another modulus (eq. 5.1) or R* (eq. 5.2)");
  coh->add_option("--gamma", c->gamma, "Interfacial energy Γ [J/m²]")->required()->check(CLI::PositiveNumber);
  coh->add_option("--youngs", c->youngs, "Young's modulus E of the material [Pa] (E* of two equal spheres: E/(2(1 − ν²)))")
      ->check(CLI::PositiveNumber);
  coh->add_option("--poisson", c->poisson, "Poisson's ratio ν")->check(CLI::Range(-0.99, 0.49))->capture_default_str();
  coh->add_option("--e-star", c->e_star, "Or E* directly [Pa]")->check(CLI::PositiveNumber);
  coh->add_option("--radius", c->radius, "Particle radius R [m] (R* of two equal spheres: R/2)")->check(CLI::PositiveNumber);
  coh->add_option("--r-star", c->r_star, "Or R* directly [m]")->check(CLI::PositiveNumber);
  coh->add_option("--density", c->density, "Particle density ρ [kg/m³]")->required()->check(CLI::PositiveNumber);
  coh->add_option("--to-youngs", c->to_youngs, "Γ at this Young's modulus [Pa] with Coh kept (eq. 5.1)")->check(CLI::PositiveNumber);
  coh->add_option("--to-r-star", c->to_r_star, "Γ at this R* [m] with the study's eq. 5.2")->check(CLI::PositiveNumber);
  coh->callback([&action, c] {
    action = [c] {
      require((c->youngs > 0) != (c->e_star > 0), "calibrate cohesion: give one of --youngs, --e-star");
      require((c->radius > 0) != (c->r_star > 0), "calibrate cohesion: give one of --radius, --r-star");
      const double E_star = c->e_star > 0 ? c->e_star : calibrate::effective_modulus(c->youngs, c->poisson, c->youngs, c->poisson);
      const double R_star = c->r_star > 0 ? c->r_star : c->radius / 2;
      fmt::print("Coh = {:.4g}  (Γ {:.4g} J/m², E* {:.4g} Pa, R* {:.4g} m, ρ {:.4g} kg/m³)\n",
                 calibrate::cohesion_number(c->gamma, E_star, R_star, c->density), c->gamma, E_star, R_star, c->density);
      if (c->to_youngs > 0) {
        const double E2 = calibrate::effective_modulus(c->to_youngs, c->poisson, c->to_youngs, c->poisson);
        fmt::print("Γ at E = {:.4g} Pa (E* {:.4g} Pa, ratio {:.4g}): {:.4g} J/m²\n", c->to_youngs, E2, E2 / E_star,
                   calibrate::scale_gamma_to_modulus(c->gamma, E_star, E2));
      }
      if (c->to_r_star > 0)
        fmt::print("Γ at R* = {:.4g} m: {:.4g} J/m²\n", c->to_r_star, calibrate::scale_gamma_to_radius(c->gamma, R_star, c->to_r_star));
      return 0;
    };
  });
}

}  // namespace pb::app
