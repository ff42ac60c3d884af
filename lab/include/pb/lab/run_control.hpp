#pragma once
/// How a lab test runs: where (if anywhere) it writes, how many threads, progress,
/// checkpoints and cancellation. The default writes nothing and prints nothing, so an
/// optimiser can call a test in-process as often as it likes.
#include <atomic>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "pb/core/error.hpp"

namespace pb::lab {

/// A progress report, sent every `RunControl::progress_every` seconds of wall time.
struct Progress {
  std::string label;           ///< e.g. "heap"
  double time = 0;             ///< simulated time [s]
  double max_time = 0;         ///< the run's limit [s]
  double fed = 1;              ///< fraction of the factories' mass or count inserted (1: none)
  std::size_t particles = 0;
  double rms_speed = 0;        ///< [m/s]
  double sphere_steps_per_s = 0;  ///< over the last report interval
  /// Wall time to max_time at the current rate per sphere, the bed growing to its full feed
  /// (the run may settle sooner).
  double eta_seconds = 0;
  /// While feeding: wall time to the end of the feed at the simulated feed rate so far and the
  /// current rate per sphere (NaN: unknown).
  double feed_eta_seconds = std::numeric_limits<double>::quiet_NaN();
  /// Tests that wait for the bed to settle: the rms speed it must stay below, for how long,
  /// and how long it has so far (settle_need 0: the test does not settle).
  double settle_speed = 0, settle_need = 0, settle_quiet = 0;
  /// Settling: wall time until the bed meets the criterion if its rms speed keeps falling
  /// exponentially at its rate over the last reports (NaN: not falling, or still feeding).
  double settle_eta_seconds = std::numeric_limits<double>::quiet_NaN();
};

struct RunControl {
  /// Output folder: the final state, profile, geometry and checkpoints go here (run_lab adds
  /// the report, <test>.json). None: no file at all.
  std::optional<std::filesystem::path> out_dir;
  int threads = 0;                                  ///< OpenMP threads for this run (0: default)
  std::function<void(const Progress&)> progress;   ///< none: silent
  double progress_every = 2.0;                      ///< [s of wall time]
  /// heap and pack: checkpoint.bin + <test>_state.json in out_dir every `checkpoint_every`
  /// seconds of simulated time and at the end (0: off); `resume` continues from them, bit
  /// for bit.
  double checkpoint_every = 0.05;
  bool resume = false;
  /// Checked at every measurement check; when set, the run stops by throwing Cancelled.
  const std::atomic<bool>* cancel = nullptr;

};

/// Thrown by a run whose RunControl::cancel was set.
struct Cancelled : Error {
  Cancelled() : Error("run cancelled") {}
};

/// A progress callback that prints one line per report (with percent fed and the ETA).
std::function<void(const Progress&)> progress_printer();

}  // namespace pb::lab
