#include "pb/dem/run.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <fstream>

#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/dem/snapshots.hpp"
#include "pb/dem/wall_geometry.hpp"

namespace pb::dem {
namespace {

using Clock = std::chrono::steady_clock;

void write_summary(const std::filesystem::path& dir, const Simulation& sim) {
  const auto& st = sim.stats();
  nlohmann::json j = {{"time", sim.time()},
                      {"steps", st.steps},
                      {"dt", sim.dt()},
                      {"wall_seconds", st.wall_seconds},
                      {"sphere_steps_per_s", st.sphere_steps_per_s()},
                      {"particles", sim.bodies().size()},
                      {"spheres", sim.elements().size()},
                      {"inserted", st.inserted},
                      {"lost", st.lost},
                      {"contacts", sim.contact_count()},
                      {"neighbour_builds", st.neighbour_builds},
                      {"threads", omp_get_max_threads()},
                      {"kinetic_energy", sim.kinetic_energy()},
                      {"units", {{"time", "s"}, {"dt", "s"}, {"wall_seconds", "s"}, {"sphere_steps_per_s", "1/s"},
                                 {"kinetic_energy", "J"}}}};
  write_file_atomic(dir / "summary.json", j.dump(2) + "\n");
}

/// A factory that could not place what it was asked for (its region full) says so.
void warn_short_factories(const Simulation& sim) {
  const auto& sc = sim.scenario();
  for (std::size_t f = 0; f < sc.factories.size(); ++f) {
    const Factory& fd = sc.factories[f];
    if (sim.time() < fd.start) continue;
    if (fd.count_mode() && sim.factory_count(static_cast<int>(f)) < fd.count)
      log::warn("dem: factories[{}] inserted {} of {} bodies: its region had no free place for the rest (make it "
                "larger, or feed at a mass_rate)",
                f, sim.factory_count(static_cast<int>(f)), fd.count);
    if (!fd.count_mode()) {
      const double due = std::min(fd.total_mass, fd.mass_rate * (sim.time() - fd.start));
      if (sim.factory_mass(static_cast<int>(f)) < 0.9 * due)
        log::warn("dem: factories[{}] inserted {:.4g} kg of the {:.4g} kg due at its rate: its region had no free place "
                  "for the rest (make it larger, or lower mass_rate)",
                  f, sim.factory_mass(static_cast<int>(f)), due);
    }
  }
}

RunStats execute(Simulation& sim, const RunOptions& opt) {
  const auto& sc = sim.scenario();
  const auto& dir = opt.out_dir;
  SnapshotSeries snapshots(sim, dir, sc.output.every, opt.resume);
  snapshots.start();
  if (!opt.resume || !std::filesystem::exists(dir / "walls.vtp")) snapshots.write_walls();
  // A checkpoint written at a snapshot's step comes after that snapshot.
  const double ck_every = sc.output.checkpoint_every;
  long next_ck = ck_every > 0 ? next_grid_index(sim.time(), sim.dt(), ck_every) : -1;
  const auto start = Clock::now();
  auto last_progress = start;
  const long steps0 = sim.stats().steps;
  const double t0 = sim.time();
  sim.run_until(sc.duration, [&] {
    const double t = sim.time();
    snapshots.after_step();
    if (next_ck > 0 && t >= next_ck * ck_every - 0.5 * sim.dt()) {
      sim.save_checkpoint(dir / "checkpoint.bin");
      ++next_ck;
    }
    if (opt.progress && (sim.stats().steps & 63) == 0) {
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() >= sc.output.progress_every) {
        last_progress = now;
        const double wall = std::chrono::duration<double>(now - start).count();
        const double rate = (sim.stats().steps - steps0) / wall;
        const double eta = (t > t0) ? wall * (sc.duration - t) / (t - t0) : 0.0;
        log::info("dem: t = {:.4g}/{:.4g} s ({:.0f} %), {:.0f} steps/s, {:.3g} sphere-steps/s, {} particles, ETA {:.0f} s",
                  t, sc.duration, 100 * t / sc.duration, rate, rate * sim.elements().size(), sim.bodies().size(), eta);
      }
    }
  });
  warn_short_factories(sim);
  if (sc.output.csv) {
    write_particles_csv(dir / "particles_final.csv", sim);
    write_spheres_csv(dir / "spheres_final.csv", sim);
  }
  if (sc.output.vtk) write_spheres_vtp(dir / "spheres_final.vtp", sim);
  sim.save_checkpoint(dir / "checkpoint.bin");
  if (walls_move(sc)) snapshots.write_walls();  // where the run left them
  write_summary(dir, sim);
  return sim.stats();
}

void prepare_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("dem: cannot create output folder '{}': {}", dir.string(), ec.message()));
}

}  // namespace

RunStats run_scenario(Scenario scenario, const RunOptions& options) {
  prepare_dir(options.out_dir);
  Simulation sim(std::move(scenario));
  if (options.resume) {
    const auto ck = options.out_dir / "checkpoint.bin";
    choose_resume_threads(ck, options.threads, "dem");
    sim.load_checkpoint(ck);
    if (sim.time() >= sim.scenario().duration - 0.5 * sim.dt()) {
      log::info("dem: the run in '{}' is already complete (t = {:.6g} s of duration {:.6g} s); to go further, raise "
                "`duration` in {} and resume again",
                options.out_dir.string(), sim.time(), sim.scenario().duration,
                sim.scenario().source.empty() ? std::string("the scenario") : sim.scenario().source.string());
      return sim.stats();
    }
  }
  return execute(sim, options);
}

RunStats run_scenario_file(const std::filesystem::path& scenario_file, const RunOptions& options) {
  std::filesystem::path source = scenario_file;
  if (options.resume) {
    const auto run_json = options.out_dir / "run.json";
    std::ifstream in(run_json);
    if (!in) throw Error(fmt::format("dem: --resume: '{}' has no run.json (not a powderbench run folder)", options.out_dir.string()));
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.contains("scenario"))
      throw Error(fmt::format("dem: --resume: '{}' is corrupt", run_json.string()));
    source = j["scenario"].get<std::string>();
    if (!std::filesystem::exists(options.out_dir / "checkpoint.bin"))
      throw Error(fmt::format("dem: --resume: no checkpoint.bin in '{}'", options.out_dir.string()));
  }
  Scenario sc = load_scenario(source);  // validates before anything is written
  prepare_dir(options.out_dir);
  if (!options.resume) {
    write_file_atomic(options.out_dir / "run.json",
                      nlohmann::json{{"scenario", std::filesystem::absolute(source).string()}}.dump(2) + "\n");
    std::ifstream in(source, std::ios::binary);
    write_file_atomic(options.out_dir / "scenario.yaml", std::string(std::istreambuf_iterator<char>(in), {}));
  }
  return run_scenario(std::move(sc), options);
}

}  // namespace pb::dem
