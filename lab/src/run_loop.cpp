// The checked run loop of every lab test: measurement checks and checkpoints on fixed grids
// of simulated time (so a resumed run checks at the same steps), progress, cancellation.
#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>

#include "lab_common.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/json_file.hpp"
#include "pb/core/log.hpp"
#include "pb/dem/snapshots.hpp"

namespace pb::lab {

ThreadScope::ThreadScope(int threads) : previous_(omp_get_max_threads()) {
  if (threads > 0) omp_set_num_threads(threads);
}
ThreadScope::~ThreadScope() { omp_set_num_threads(previous_); }

bool SettleTracker::update(double t, double rms, bool ready) {
  if (!ready || rms >= spec.speed) {
    since = -1;
    return false;
  }
  if (since < 0) since = t;
  return t - since >= spec.time;
}

double settle_time_left(double t0, double rms0, double t1, double rms1, const SettleSpec& spec, double quiet) {
  const double quiet_left = std::max(0.0, spec.time - quiet);
  if (rms1 < spec.speed) return quiet_left;
  if (!(t1 > t0) || !(rms1 > 0) || !(rms0 > rms1)) return std::numeric_limits<double>::quiet_NaN();
  const double decay = std::log(rms0 / rms1) / (t1 - t0);  // of ln(rms speed) [1/s]
  return std::log(rms1 / spec.speed) / decay + spec.time;
}

LabCheckpointFiles lab_checkpoint_files(const std::filesystem::path& dir, const std::string& kind) {
  return {dir / "checkpoint.bin", dir / (kind + "_state.json")};
}

Checkpointing lab_checkpoints(Simulation& sim, const RunControl& rc, const std::string& kind,
                              std::function<nlohmann::json()> state) {
  if (!rc.out_dir || rc.checkpoint_every < 0) return {};
  return {rc.checkpoint_every, [&sim, dir = *rc.out_dir, kind, state = std::move(state)] {
            nlohmann::json st = state();
            st["time"] = sim.time();
            const LabCheckpointFiles files = lab_checkpoint_files(dir, kind);
            sim.save_checkpoint(files.engine);
            write_file_atomic(files.state, st.dump() + "\n");
          }};
}

bool has_lab_checkpoint(const std::filesystem::path& dir, const std::string& kind) {
  const LabCheckpointFiles files = lab_checkpoint_files(dir, kind);
  return std::filesystem::exists(files.engine) && std::filesystem::exists(files.state);
}

nlohmann::json resume_lab_run(Simulation& sim, const RunControl& rc, const std::string& kind) {
  if (!rc.out_dir) throw Error(fmt::format("{}: --resume needs the output folder of the run", kind));
  const auto [ck, state] = lab_checkpoint_files(*rc.out_dir, kind);
  if (!has_lab_checkpoint(*rc.out_dir, kind))
    throw Error(fmt::format("{}: --resume: no checkpoint.bin and {}_state.json in {}", kind, kind, rc.out_dir->string()));
  dem::choose_resume_threads(ck, rc.threads, kind);
  sim.load_checkpoint(ck);
  nlohmann::json st = read_json_file(state);
  if (!st.contains("time") || !st["time"].is_number() || st["time"].get<double>() != sim.time())
    throw Error(fmt::format("{}: --resume: {} and checkpoint.bin are from different times (interrupted while saving?)",
                            kind, state.string()));
  log::info("{}: resumed at t = {:.4f} s", kind, sim.time());
  return st;
}

namespace {

/// Fraction of what the factories will insert that is in (by mass, or by count).
double fed_fraction(const Simulation& sim) {
  const auto& f = sim.scenario().factories;
  if (f.empty() || sim.factories_done()) return 1.0;
  double want = 0, have = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (f[k].count_mode()) {
      const double m = sim.scenario().materials.material(f[k].material).density * sim.scenario().shapes[f[k].shape].volume *
                       f[k].size.mean_cube();
      want += f[k].count * m;
    } else {
      want += f[k].total_mass;
    }
    have += sim.factory_mass(static_cast<int>(k));
  }
  return want > 0 ? std::min(1.0, have / want) : 1.0;
}

/// Wall time to advance `steps` steps at `rate` sphere-steps/s while the bed grows
/// linearly from n0 to n1 spheres.
double wall_for_steps(double steps, double n0, double n1, double rate) {
  return rate > 0 ? std::max(0.0, steps) * 0.5 * (n0 + n1) / rate : std::numeric_limits<double>::infinity();
}

}  // namespace

std::function<void(const Progress&)> progress_printer() {
  return [](const Progress& p) {
    std::string state;
    if (p.fed < 1) {
      state = fmt::format("fed {:.0f} %", 100 * p.fed);
      if (std::isfinite(p.feed_eta_seconds)) state += fmt::format(" (feed done in ~{:.0f} s)", p.feed_eta_seconds);
    } else if (p.settle_need > 0) {
      state = fmt::format("fed 100 %, settling: rms speed {:.3g} m/s, needs < {:.3g} m/s for {:.3g} s ({:.0f} % so far)",
                          p.rms_speed, p.settle_speed, p.settle_need, 100 * std::min(1.0, p.settle_quiet / p.settle_need));
      if (p.settle_eta_seconds <= p.eta_seconds)  // else max_time comes first (NaN: no estimate)
        state += fmt::format(", at rest in ~{:.0f} s if it slows as it did lately", p.settle_eta_seconds);
    } else {
      state = fmt::format("rms speed {:.3g} m/s", p.rms_speed);
    }
    log::info("{}: t = {:.3f} s (max {:.3g}), {}, {} particles, {:.3g} sphere-steps/s, ETA ≤ ~{:.0f} s", p.label, p.time,
              p.max_time, state, p.particles, p.sphere_steps_per_s, p.eta_seconds);
  };
}

bool run_checked(Simulation& sim, double check_dt, double max_time, const RunControl& rc, const std::string& label,
                 const std::function<bool()>& check, const Checkpointing& ck, const std::string& series,
                 const SettleTracker* settle) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last = start;
  double work_at_last = sim.stats().element_steps;
  const double t0 = sim.time(), fed0 = fed_fraction(sim);
  auto next_on_grid = [&](double every) { return dem::next_grid_index(sim.time(), sim.dt(), every) * every; };
  double next_check = next_on_grid(check_dt);
  double next_ck = ck.every > 0 ? next_on_grid(ck.every) : std::numeric_limits<double>::infinity();
  std::deque<std::pair<double, double>> rms_seen;  // (time, rms speed) of the last progress reports
  std::optional<dem::SnapshotSeries> snapshots;
  if (rc.out_dir && sim.scenario().output.every > 0) {
    std::filesystem::create_directories(*rc.out_dir / series);
    snapshots.emplace(sim, *rc.out_dir / series, sim.scenario().output.every, rc.resume);
    snapshots->start();
    snapshots->write_walls();
  }
  while (sim.time() < max_time - 0.5 * sim.dt()) {
    sim.step();
    if (snapshots) snapshots->after_step();
    if (sim.time() < next_check - 0.5 * sim.dt()) continue;
    next_check = next_on_grid(check_dt);
    if (rc.cancel && rc.cancel->load(std::memory_order_relaxed)) throw Cancelled();
    const bool done = check();
    if (sim.time() >= next_ck - 0.5 * sim.dt()) {
      ck.save_now();
      next_ck = next_on_grid(ck.every);
    }
    if (done) return true;
    if (rc.progress) {
      const auto now = Clock::now();
      const double window = std::chrono::duration<double>(now - last).count();
      if (window >= rc.progress_every) {
        last = now;
        Progress p;
        p.label = label;
        p.time = sim.time();
        p.max_time = max_time;
        p.fed = fed_fraction(sim);
        p.particles = sim.bodies().size();
        p.rms_speed = rms_speed(sim);
        p.sphere_steps_per_s = (sim.stats().element_steps - work_at_last) / window;
        work_at_last = sim.stats().element_steps;
        // A growing bed slows as it fills: the feed's end in simulated time (its mass rate so
        // far), the spheres then (those in now over the fraction fed), the steps to each.
        const double t = sim.time(), n_now = static_cast<double>(sim.elements().size());
        const bool feeding = p.fed < 1 && p.fed > fed0;
        const double t_fed = feeding ? t + (1 - p.fed) * (t - t0) / (p.fed - fed0) : t;
        const double n_fed = feeding ? n_now / p.fed : n_now;
        const double rate = p.sphere_steps_per_s;
        if (feeding) p.feed_eta_seconds = wall_for_steps((t_fed - t) / sim.dt(), n_now, n_fed, rate);
        if (t_fed < max_time) {
          p.eta_seconds = (feeding ? p.feed_eta_seconds : 0.0) +
                          wall_for_steps((max_time - t_fed) / sim.dt(), n_fed, n_fed, rate);
        } else {  // the run ends while feeding, with the bed part of the way to n_fed
          const double n_end = n_now + (n_fed - n_now) * (max_time - t) / (t_fed - t);
          p.eta_seconds = wall_for_steps((max_time - t) / sim.dt(), n_now, n_end, rate);
        }
        if (settle) {
          p.settle_speed = settle->spec.speed;
          p.settle_need = settle->spec.time;
          p.settle_quiet = settle->since >= 0 ? sim.time() - settle->since : 0.0;
          // The decay over the last ~10 reports since the feed ended (a feeding bed's speeds
          // would make it look steep), so one noisy report does not swing it.
          if (p.fed < 1) {
            rms_seen.clear();
          } else {
            rms_seen.emplace_back(t, p.rms_speed);
            if (rms_seen.size() > 10) rms_seen.pop_front();
            const double left = settle_time_left(rms_seen.front().first, rms_seen.front().second, t, p.rms_speed,
                                                 settle->spec, p.settle_quiet);
            if (std::isfinite(left)) p.settle_eta_seconds = wall_for_steps(left / sim.dt(), n_now, n_now, rate);
          }
        }
        rc.progress(p);
      }
    }
  }
  return false;
}

}  // namespace pb::lab
