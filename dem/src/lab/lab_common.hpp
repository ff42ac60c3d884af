#pragma once
// Shared pieces of the lab tests: a strict reader for the test's config section, shape
// scaling, feed factories, the settle-and-stop loop and the final-state outputs.
#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pb/core/sphere.hpp"
#include "pb/dem/lab/heap_profile.hpp"
#include "pb/dem/lab/lab_geometry.hpp"
#include "pb/dem/lab/lab_tests.hpp"
#include "pb/dem/scenario.hpp"
#include "pb/dem/simulation.hpp"

namespace pb::dem::lab {

/// One mapping of the config, with errors "FILE: KEY.PATH: message".
class Cfg {
 public:
  Cfg(nlohmann::json j, std::string file, std::string key) : j_(std::move(j)), file_(std::move(file)), key_(std::move(key)) {}
  [[noreturn]] void fail(const std::string& sub, const std::string& msg) const;
  void allow(std::initializer_list<const char*> keys) const;
  bool has(const char* k) const { return j_.contains(k) && !j_[k].is_null(); }
  /// True if the key is given as `false` (e.g. `funnel: false`).
  bool is_false(const char* k) const { return j_.contains(k) && j_[k].is_boolean() && !j_[k].get<bool>(); }
  double number(const char* k) const;
  double number(const char* k, double def) const { return has(k) ? number(k) : def; }
  double positive(const char* k, double def) const;
  long integer(const char* k, long def) const;
  std::string text(const char* k) const;
  std::string text(const char* k, const std::string& def) const { return has(k) ? text(k) : def; }
  Eigen::Vector3d vec3(const char* k, const Eigen::Vector3d& def) const;
  std::vector<double> numbers(const char* k) const;
  Cfg sub(const char* k) const;
  std::vector<Cfg> list(const char* k) const;
  const std::string& file() const { return file_; }
  std::string path(const std::string& sub) const { return key_.empty() ? sub : key_ + "." + sub; }

 private:
  nlohmann::json j_;
  std::string file_, key_;
};

/// Loads CONFIG: the scenario (walls/factories of the file are kept) and the section `kind`.
struct LabConfig {
  Scenario scenario;
  Cfg section;
};
LabConfig load_lab_config(const std::filesystem::path& path, const std::string& kind, const LabOptions& o);

int shape_index(const Scenario& s, const std::string& name, const Cfg& where, const std::string& key);
int material_index(const Scenario& s, const std::string& name, const Cfg& where, const std::string& key);

/// Multiplies every shape's size by `scale` (masses by scale³).
void scale_shapes(Scenario& s, double scale);

/// Feed entries {shape, material, mass_rate + total_mass | count, start} → factories in `region`.
void add_feed(Scenario& s, const Cfg& section, const char* key, const Eigen::AlignedBox3d& region,
              const Eigen::Vector3d& velocity);

/// Largest element diameter over the scenario's shapes.
double largest_element_diameter(const Scenario& s);

struct ElementData {
  std::vector<Sphere> spheres;
  std::vector<double> mass, volume;  ///< each element's share of its body's mass / volume
};
ElementData element_data(const Simulation& sim);

/// √(mean body speed²) [m/s].
double rms_speed(const Simulation& sim);

/// Periodic checkpoints of a lab run: `save` every `every` seconds of simulated time (0: off).
struct Checkpointing {
  double every = 0;
  std::function<void()> save;
};

/// Checkpoints of test `kind`: the engine's checkpoint.bin and `state()` (what the
/// measurement has gathered) in <kind>_state.json, stamped with the simulated time.
Checkpointing lab_checkpoints(Simulation& sim, const LabOptions& o, const std::string& kind,
                              std::function<nlohmann::json()> state);

/// --resume: loads checkpoint.bin into `sim` and returns the measurement state saved with it.
/// Throws pb::Error if either is missing or they are from different times (an interrupted save).
nlohmann::json resume_lab_run(Simulation& sim, const LabOptions& o, const std::string& kind);

/// Steps the simulation, calling `check` every `check_dt` of simulated time (on a fixed time
/// grid), until `check` returns true or `max_time` is reached; saves checkpoints; prints a
/// progress line every 2 s of wall time. Returns true if `check` stopped it.
bool run_checked(Simulation& sim, double check_dt, double max_time, bool progress, const std::string& label,
                 const std::function<bool()>& check, const Checkpointing& checkpoints = {});

/// Settled: rms speed below `speed` for `time` seconds while `ready` holds.
struct SettleTracker {
  double speed = 0.01, time = 0.1;
  double since = -1;
  bool update(double t, double rms, bool ready);
};
SettleTracker settle_tracker(const Cfg& section);

/// The current bodies as particles (state for a second phase: continue, open a gate, vibrate).
std::vector<Particle> particles_of(const Simulation& sim);

/// Reads a particles_*.csv (id,shape,material,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,…) with
/// shape and material names resolved in `s`.
std::vector<Particle> read_particles_csv(const std::filesystem::path& path, const Scenario& s);

/// particles_final.csv, spheres_final.csv, spheres_final.vtp in `dir`.
void write_final_state(const std::filesystem::path& dir, const Simulation& sim, const std::string& stem = "final");

/// Steps, dt, wall time, throughput, particles, lost.
nlohmann::json run_json(const Simulation& sim);

/// One side of the angle-of-repose measurement as JSON (null when not measurable).
nlohmann::json slope_json(const SlopeMeasurement& s);

/// Writes `report` to dir/<kind>.json atomically.
void write_report(const std::filesystem::path& dir, const std::string& kind, const nlohmann::json& report);

// Heap box and funnel (heap_test.cpp), shared with discharge and vibrate.


BoxSpec read_box(const Cfg& c);
FunnelSpec read_funnel(const Cfg& c, const BoxSpec& box);
void add_box_walls(Scenario& s, const BoxSpec& b, int material);
void add_funnel_wall(Scenario& s, const FunnelSpec& f, int material);
Eigen::AlignedBox3d funnel_feed_region(const FunnelSpec& f, double feed_height);

// The tests (one file each).
nlohmann::json run_heap(const std::filesystem::path& config, const LabOptions& o);
nlohmann::json run_pack(const std::filesystem::path& config, const LabOptions& o);
nlohmann::json run_drop(const std::filesystem::path& config, const LabOptions& o);
nlohmann::json run_discharge(const std::filesystem::path& config, const LabOptions& o);
nlohmann::json run_vibrate(const std::filesystem::path& config, const LabOptions& o);

}  // namespace pb::dem::lab
