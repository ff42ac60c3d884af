#pragma once
// Shared pieces of the lab tests: feeds, shape scaling, element data, the checked run loop
// with checkpoints and progress, the heap box and funnel, and the final-state outputs.
#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pb/core/config_node.hpp"
#include "pb/core/sphere.hpp"
#include "pb/dem/scenario.hpp"
#include "pb/dem/simulation.hpp"
#include "pb/lab/heap_profile.hpp"
#include "pb/lab/lab_geometry.hpp"
#include "pb/lab/lab_types.hpp"
#include "pb/lab/run_control.hpp"

namespace pb::lab {

using dem::Particle;
using dem::Scenario;
using dem::Simulation;
using dem::Wall;

// ---- set-up --------------------------------------------------------------------------
/// The factories of list `key` of a test's section (at least one).
Feed read_feed(const ConfigNode& section, const char* key, const Scenario& s);
/// The feed's factories in `region`, added to the scenario.
void add_feed(Scenario& s, const Feed& feed, const Eigen::AlignedBox3d& region, const Eigen::Vector3d& velocity);
SettleSpec read_settle(const ConfigNode& section);
/// Multiplies a shape's size by `scale` (masses by scale³).
void scale_shape(dem::Shape& shape, double scale);
void scale_shapes(Scenario& s, double scale);
/// Largest element diameter over the scenario's shapes.
double largest_element_diameter(const Scenario& s);
/// The highest point of any element sphere [m] (0 with none).
double highest_element_top(const Simulation& sim);

BoxSpec read_box(const ConfigNode& c);
FunnelSpec read_funnel(const ConfigNode& c, const BoxSpec& box);
/// Box walls: floor and side planes (infinite), front and back as finite rectangles so the
/// wider funnel above the box is not cut by them.
void add_box_walls(Scenario& s, const BoxSpec& b, int material);
void add_funnel_wall(Scenario& s, const FunnelSpec& f, int material);
/// Factory region inside the funnel's upper cone.
Eigen::AlignedBox3d funnel_feed_region(const FunnelSpec& f, double feed_height);

// ---- the run -------------------------------------------------------------------------
/// Sets RunControl::threads for the calling thread while in scope.
class ThreadScope {
 public:
  explicit ThreadScope(int threads);
  ~ThreadScope();
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

 private:
  int previous_ = 0;
};

/// Settled: rms speed below the spec's speed for its time while `ready` holds.
struct SettleTracker {
  SettleSpec spec;
  double since = -1;
  bool update(double t, double rms, bool ready);
};

/// Simulated time a bed still needs to meet `spec` (`quiet` of its quiet time done) if its rms
/// speed keeps falling exponentially as it fell from rms0 at t0 to rms1 at t1; NaN when it is
/// not falling.
double settle_time_left(double t0, double rms0, double t1, double rms1, const SettleSpec& spec, double quiet);

/// Periodic checkpoints of a lab run: `save` every `every` seconds of simulated time (0: off).
struct Checkpointing {
  double every = 0;
  std::function<void()> save;
  void save_now() const {
    if (save) save();
  }
};

/// Checkpoints of test `kind` (only with an output folder): the engine's checkpoint.bin and
/// `state()` (what the measurement has gathered) in <kind>_state.json, stamped with the time.
Checkpointing lab_checkpoints(Simulation& sim, const RunControl& rc, const std::string& kind,
                              std::function<nlohmann::json()> state);

/// The two files of a checkpoint of test `kind` in `dir`: the engine's checkpoint.bin and the
/// measurement's <kind>_state.json.
struct LabCheckpointFiles {
  std::filesystem::path engine, state;
};
LabCheckpointFiles lab_checkpoint_files(const std::filesystem::path& dir, const std::string& kind);

/// Whether `dir` holds both files of a checkpoint of test `kind`.
bool has_lab_checkpoint(const std::filesystem::path& dir, const std::string& kind);

/// rc.resume: loads checkpoint.bin into `sim` and returns the measurement state saved with
/// it. Throws pb::Error if either is missing or they are from different times.
nlohmann::json resume_lab_run(Simulation& sim, const RunControl& rc, const std::string& kind);

/// Steps the simulation, calling `check` every `check_dt` of simulated time (on a fixed time
/// grid), until `check` returns true or `max_time` is reached; saves checkpoints, reports
/// progress, honours cancellation. Returns true if `check` stopped it. With an output folder
/// and the scenario's `output.every`, a ParaView series goes to <out>/`series` (dem::SnapshotSeries).
/// With `settle`, progress reports how far the bed is from settled.
bool run_checked(Simulation& sim, double check_dt, double max_time, const RunControl& rc, const std::string& label,
                 const std::function<bool()>& check, const Checkpointing& checkpoints = {},
                 const std::string& series = "series", const SettleTracker* settle = nullptr);

// ---- measurements --------------------------------------------------------------------
struct ElementData {
  std::vector<Sphere> spheres;
  std::vector<double> mass, volume;  ///< each element's share of its body's mass / volume
};
ElementData element_data(const Simulation& sim);
/// √(mean body speed²) [m/s].
double rms_speed(const Simulation& sim);
/// The current bodies as particles (state for a second phase: open a gate, vibrate).
std::vector<Particle> particles_of(const Simulation& sim);
RunSummary run_summary(const Simulation& sim);

// ---- outputs -------------------------------------------------------------------------
/// particles_<stem>.csv, spheres_<stem>.csv, spheres_<stem>.vtp in `dir`.
void write_final_state(const std::filesystem::path& dir, const Simulation& sim, const std::string& stem = "final");
/// One side of the angle-of-repose measurement as JSON (null when not measurable).
nlohmann::json slope_json(const SlopeMeasurement& s);
/// The funnel's dimensions as JSON.
nlohmann::json funnel_json(const FunnelSpec& f);
/// null for an absent value.
nlohmann::json optional_json(const std::optional<double>& v);

}  // namespace pb::lab
