#pragma once
/// The DEM engine: configure (Scenario) → initialise → step/run. Structure-of-arrays state,
/// linked-cell neighbour list with a Verlet skin, contact history keyed by pair, OpenMP with
/// per-thread force buffers reduced in a fixed order (same seed and thread count ⇒ same
/// result, bit for bit, including across checkpoint/resume).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pb/dem/scenario.hpp"

namespace pb::dem {

/// Rigid bodies (a sphere is a body with one element).
struct BodyState {
  std::vector<long> id;
  std::vector<int> shape, material;
  std::vector<Eigen::Vector3d> x, v, omega;   ///< centre of mass, velocity, angular velocity (world)
  std::vector<Eigen::Vector3d> L;             ///< angular momentum (world)
  std::vector<Eigen::Quaterniond> q;          ///< orientation body → world
  std::vector<double> mass;
  std::vector<Eigen::Vector3d> inertia;       ///< principal moments [kg m²]
  std::vector<double> scale;                  ///< size factor of its shape (1: as defined)
  std::vector<Eigen::Vector3d> force, torque; ///< last evaluated totals (incl. gravity), without:
  /// the normal impulses of the sub-stepped contacts over the coming step [N s], and their
  /// displacement effect beyond it [kg m] (Scenario::substep_normal; zero for clumps)
  std::vector<Eigen::Vector3d> impulse, shift;
  std::size_t size() const { return id.size(); }
};

/// Element spheres, world frame.
struct ElementState {
  std::vector<int> body;
  std::vector<Eigen::Vector3d> x;
  std::vector<double> r;
  std::size_t size() const { return body.size(); }
};

struct RunStats {
  long steps = 0;
  long lost = 0;            ///< bodies removed on leaving the domain
  long inserted = 0;        ///< bodies inserted by factories
  long neighbour_builds = 0;
  double wall_seconds = 0.0;
  long steps_on_fewer_threads = 0;  ///< steps computed by fewer threads than configured (a shared machine)
  double element_steps = 0.0;  ///< Σ over the steps of the element count: the work of a bed that grows or shrinks
  /// Spheres (clump elements) advanced per second of wall time, over the whole run.
  double sphere_steps_per_s() const { return wall_seconds > 0 ? element_steps / wall_seconds : 0.0; }
};

class Simulation {
 public:
  explicit Simulation(Scenario scenario);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advances one time step. Throws pb::Error on blow-up (NaN, overlap beyond
  /// scenario.max_overlap × radius) naming the likely cause.
  void step();
  /// Steps until time() >= t_end (within dt/2); calls `after_step` after each step.
  void run_until(double t_end, const std::function<void()>& after_step = {});

  double time() const;
  double dt() const;
  const Scenario& scenario() const;
  const BodyState& bodies() const;
  const ElementState& elements() const;
  const RunStats& stats() const;
  /// The force on body i over the last step, every contact in [N]: force + impulse/dt
  /// (BodyState::force leaves out the sub-stepped normal contacts).
  Eigen::Vector3d total_force(int i) const;
  /// Translational + rotational kinetic energy [J].
  double kinetic_energy() const;
  /// Total angular momentum about the origin [kg m²/s].
  Eigen::Vector3d angular_momentum() const;
  /// Number of active sphere–sphere and sphere–wall contacts after the last step.
  std::size_t contact_count() const;
  /// Number of element pairs in the neighbour list (within r_i + r_j + skin at its build).
  std::size_t neighbour_pairs() const;
  /// True once every factory has inserted all it will (count reached, or no further body
  /// fits under total_mass).
  bool factories_done() const;
  /// Mass inserted so far by factory f [kg].
  double factory_mass(int f) const;
  /// Bodies inserted so far by factory f.
  long factory_count(int f) const;
  /// Current displacement of wall w from its rest position.
  Eigen::Vector3d wall_displacement(int w) const;
  /// Wall w moves by `motion` from now on (e.g. a drum that starts turning once filled). It
  /// must leave the wall where it is now (the same pose at this time); throws pb::Error
  /// otherwise or for a motion the wall cannot have. A checkpoint made after it resumes
  /// only into a scenario that has the new motion.
  void set_wall_motion(int w, const Motion& motion);
  /// Adds a body now (used by tests and lab tests); returns its index. Body indices change
  /// when the engine sorts the bodies in space (after insertions, every 20 neighbour
  /// builds, from 1,000 bodies); ids do not.
  int add_particle(const Particle& p);
  /// Threads that compute the configured thread count's shares (0: as many as make the
  /// steps fastest, probed every few hundred steps; the result is the same bit for bit).
  void set_threads_in_use(int n);
  /// Whether a step may run its drift inside the force pass's threads, each share's bodies
  /// by the thread that then evaluates their contacts (plain spheres, on the steps where
  /// nothing can happen between the two: no insertion, loss or neighbour build). Default
  /// on; the result is the same either way, bit for bit (off: for comparisons).
  void set_drift_in_force_pass(bool allowed);
  /// Steps since construction (or the last load) that ran their drift in the force pass.
  long steps_drifted_in_force_pass() const;

  /// Complete state for a bit-for-bit resume, written atomically, with a checksum, the
  /// fingerprint of the scenario and the thread count.
  void save_checkpoint(const std::filesystem::path& path) const;
  /// Restores a checkpoint made from the same scenario (same materials, shapes, walls,
  /// factories, initial bodies; the duration and outputs may differ). A damaged, truncated
  /// or foreign file is a pb::Error naming it; after one, this simulation must not be used.
  void load_checkpoint(const std::filesystem::path& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The OpenMP team size of the run that wrote a checkpoint (its force sums' order: a resume
/// on another count goes on, but not bit for bit).
int checkpoint_threads(const std::filesystem::path& checkpoint);

/// Before a resume: with `requested` = 0 (no --threads) the run goes on with the
/// checkpoint's thread count (omp_set_num_threads); with another count it warns that the
/// result will not be bit for bit. `who` starts the message.
void choose_resume_threads(const std::filesystem::path& checkpoint, int requested, const std::string& who);

}  // namespace pb::dem
