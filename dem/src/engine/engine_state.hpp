#pragma once
// The engine's state, grouped by concept, and the declarations of its parts. Each part is a
// file of its own: set-up, bodies and the step (simulation.cpp), pair contacts
// (pair_contacts.cpp), wall contacts (wall_contacts.cpp), the force pass (force_pass.cpp),
// the thread shares (thread_shares.cpp), integration (integration.cpp), factories
// (factories.cpp) and checkpoints (checkpoint.cpp). Tiny per-body helpers the hot loops
// call are defined here, so that every part inlines them.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "done_mark.hpp"
#include "element_records.hpp"
#include "mesh_wall.hpp"
#include "neighbour_list.hpp"
#include "pair_batch.hpp"
#include "pb/dem/contact_law.hpp"
#include "pb/dem/simulation.hpp"
#include "sphere_integrator.hpp"

namespace pb::dem {

/// Analytic wall: a plane (radius 0; normal towards the particles) or the inside of an
/// infinite cylinder (point on the axis, normal = axis direction, radius > 0).
struct PlaneWall {
  int wall;
  int material;
  Eigen::Vector3d point, normal;
  double radius = 0.0;
  /// Distance of x from the wall surface (positive on the particles' side) with the wall's
  /// point at `origin`; `n` gets the unit normal there (towards the particles).
  double gap(const Eigen::Vector3d& x, const Eigen::Vector3d& origin, Eigen::Vector3d& n) const {
    const Eigen::Vector3d rel = x - origin;
    const double along = rel.dot(normal);
    n = normal;
    if (radius <= 0.0) return along;
    const Eigen::Vector3d radial = rel - along * normal;  // inside a cylinder: to the mantle, inwards
    const double rho = radial.norm();
    n = rho > 0.0 ? Eigen::Vector3d(-radial / rho) : Eigen::Vector3d::UnitX();
    return radius - rho;
  }
};

struct MeshWall {
  int wall;
  TriangleGrid grid;
};

struct MeshContactMemory {
  long key;  ///< memory_key(mesh, triangle)
  ContactHistory history;
};

/// Keys of a mesh triangle: (mesh << 24 | triangle) in the candidate lists, (mesh << 32 |
/// triangle) in the contact memory.
inline int candidate_key(std::size_t mesh, int triangle) { return static_cast<int>(mesh << 24) | triangle; }
inline int candidate_mesh(int key) { return key >> 24; }
inline int candidate_triangle(int key) { return key & 0xFFFFFF; }
inline long memory_key(std::size_t mesh, int triangle) { return (static_cast<long>(mesh) << 32) | triangle; }
inline long memory_mesh(long key) { return key >> 32; }
inline long memory_triangle(long key) { return key & 0xFFFFFFFF; }

/// A listed pair: element i and its index k in the neighbour list.
struct PairRef {
  int i, k;
};

/// A sub-stepped normal contact's step on element k: its impulse J [N s] and displacement
/// effect P [kg m] (few contacts are sub-stepped at a time, so these are listed, not summed
/// into per-element arrays every step).
struct ImpulseEntry {
  int element;
  Eigen::Vector3d J, P;
};

/// Below this many elements/bodies a loop runs on one thread (fork/join costs more).
constexpr std::size_t kParallelMin = 512;

struct FactoryState {
  long inserted = 0;
  double mass = 0.0;  ///< the actual masses of the bodies inserted [kg]
  long next_attempt_step = 0;
  double next_scale = 0.0;  ///< size of the next body, drawn when the one before was placed (0: not yet)
};


/// How many threads compute a step's shares: all of them, or fewer while that is faster
/// (another process holding a core: two threads then wait on each other every step). The
/// current size runs; every `interval` steps each alternative runs a few steps, and the one
/// with the lowest median step time is kept (10 % better to switch). The interval doubles
/// while nothing changes. Not state: the shares, and so the result, do not depend on it.
class TeamTuner {
 public:
  int fixed = 0;  ///< > 0: always this many (tests, benchmarks)
  int size(int threads);
  void record(double seconds);
  bool fewer() const { return last_ < threads_; }

 private:
  static constexpr int kWindow = 24, kSkip = 4;  // steps per probe, of which the first are not timed
  static constexpr long kFirstInterval = 256, kLongestInterval = 8192;
  void start(int threads);
  int next_candidate(int from) const;  // first candidate index ≥ from other than the current team, or −1
  int threads_ = 0, current_ = 0, last_ = 0;
  std::vector<int> candidates_;
  int probing_ = -1;  // index into candidates_, or −1
  long since_ = 0, interval_ = kFirstInterval;
  std::vector<double> steady_, probe_;
};

struct Simulation::Impl {
  // ---- scenario and clock ------------------------------------------------------------
  Scenario sc;
  double dt = 0.0, t = 0.0;
  long step_index = 0;
  RunStats stats;

  // ---- bodies and elements -----------------------------------------------------------
  BodyState b;
  ElementState e;
  std::vector<int> e_local;       // element index within its shape
  std::vector<int> body_first;    // first element of each body (elements of a body are contiguous)
  long next_id = 0;
  std::vector<char> shape_is_sphere;  // one element at the centroid: isotropic inertia, no lever arms
  bool bodies_changed = false;        // bodies added/removed since the last drift

  // ---- per-step element records ------------------------------------------------------
  // Velocities at the force evaluation time t+dt, predicted from the half-step values with
  // the previous forces (second-order accurate damping; plain half-step velocities bias
  // strongly damped impacts by several per cent), copied with everything else a contact
  // needs into one record per element (xr, kin), so the pair loop reads two records per
  // pair instead of a dozen body arrays.
  std::vector<ElementPos> xr;
  std::vector<ElementKin> kin;
  std::vector<double> spin_inv;              // per element: 1/|ω| of kin.w (0: not spinning), for ω̂ = ω/|ω|
  std::vector<int> elem_material;            // per element: its body's material
  std::vector<int> elem_has_arm;             // per element: 1 for a clump element (int: see collect_pairs)
  std::vector<Eigen::Vector3d> elem_arm;     // per element: centre − body centre (clumps; refreshed each step)
  std::vector<double> inv_mass;              // per body
  std::vector<Eigen::Vector3d> inv_inertia;  // per body, principal
  std::vector<double> sphere_inertia, sphere_inv_inertia;  // per body, I and 1/I (plain spheres: all axes alike)
  /// Bodies whose b.impulse or b.shift is not zero (the last force pass's sub-stepped
  /// contacts), each once (has_impulse: 1 for them); rebuilt by refresh_body_constants
  /// after bodies change.
  std::vector<int> impulse_bodies;
  std::vector<char> has_impulse;  // per body
  bool derived_stale = true;                 // bodies added/removed/loaded since the last refresh
  double max_disp2 = 0.0;                    // largest squared element displacement since the build
  /// From the last final kick of plain spheres: no body moves farther than this in the
  /// coming drift (HUGE_VAL: not known, as after a load or with clumps).
  double next_drift_bound = HUGE_VAL;
  bool fuse_allowed = true;  // Simulation::set_drift_in_force_pass
  long fused_steps = 0;      // steps that drifted in the force pass
  /// The smallest distance of a body centre to the domain's faces at the last neighbour
  /// build (−HUGE_VAL: not known, as after a load; HUGE_VAL: no domain).
  double build_domain_margin = -HUGE_VAL;

  std::vector<std::array<int, 2>> sphere_runs;  // [first, last) runs of consecutive plain sphere bodies
  std::vector<int> general_bodies;              // the other bodies (clumps)
  int single_material = -1;                     // the material of every body, or −1 (mixed)

  // ---- neighbours --------------------------------------------------------------------
  NeighbourList nl;
  double skin = 0.0, reach = 0.0;
  double rmax = 0.0;  // largest element radius any body can have (largest_element_radius)
  double adhesion_work = 0.0;  // per body, for the blow-up check's energy scale (JKR)
  bool rebuild_needed = true;
  std::vector<int> pending_new_to_old;

  // ---- walls and their contact memory ------------------------------------------------
  std::vector<PlaneWall> planes;
  std::vector<MeshWall> meshes;
  std::vector<ContactHistory> plane_history;              // element × plane
  std::vector<std::uint8_t> plane_active;                 // element × plane: history in use
  std::vector<std::vector<int>> mesh_candidates;          // element → candidate_key(mesh, tri)
  std::vector<std::vector<MeshContactMemory>> mesh_memory;
  std::vector<Eigen::Vector3d> mesh_ref_disp;             // mesh displacements at the last build
  std::vector<double> mesh_ref_angle;                     // and spin angles
  std::vector<double> mesh_spin_radius;                   // farthest vertex from its spin axis (0: none)
  std::vector<int> plane_cand_offset, plane_cand;         // element → planes within reach (CSR)
  std::vector<Eigen::Vector3d> plane_ref_disp;            // plane displacements at the last build
  /// Elements with a wall within reach at the last build, or a mesh contact memory: the
  /// only ones the wall loop visits (in a bed, most elements touch no wall).
  std::vector<int> wall_elements;
  // This step's wall positions and velocities, computed once per step, not per element.
  std::vector<Eigen::Vector3d> plane_origin, plane_velocity, mesh_disp, mesh_velocity;
  // Spinning walls: ω and the axis point now (a wall point x moves at velocity + ω × (x − pivot)).
  std::vector<Eigen::Vector3d> plane_spin, plane_pivot, mesh_spin, mesh_pivot;
  std::vector<char> mesh_turns;                 // per mesh: has a spin
  std::vector<Eigen::Matrix3d> mesh_rot;        // R(θ) now (a turning mesh)
  /// Point x (world, now) in the frame of mesh m at rest: R(θ)ᵀ (x − pivot − u) + pivot.
  Eigen::Vector3d to_mesh_rest(std::size_t m, const Eigen::Vector3d& x) const {
    if (!mesh_turns[m]) return x - mesh_disp[m];
    return mesh_rot[m].transpose() * (x - mesh_pivot[m]) + sc.walls[meshes[m].wall].motion.spin.pivot;
  }
  void update_wall_motion();   // the arrays above at time t

  // ---- factories ---------------------------------------------------------------------
  std::vector<FactoryState> factories;
  std::mt19937_64 rng;

  // ---- thread shares and per-thread buffers ------------------------------------------
  std::vector<std::vector<Eigen::Vector3d>> tf, tt;  // per-thread force/torque buffers
  /// A share's own vector in a cache line of its own: a thread's push_back or resize writes
  /// the vector's header, which must not share a line with another share's.
  template <class T>
  struct alignas(64) ShareVector {
    std::vector<T> v;
  };
  std::vector<ShareVector<ImpulseEntry>> t_impulses;  // each share's sub-stepped contacts, in its pair order
  std::vector<ShareVector<int>> t_impulse_bodies;     // each share's part of the next impulse_bodies
  std::vector<ShareVector<PairRef>> pair_refs;        // each share's pairs in contact this step
  /// Each share's SoA batch for the pair kernel and for the wall kernel, made by the thread
  /// that first computes the share (in its own malloc arena, first touched there: made by the
  /// master, the other thread's gather lost in some heap layouts; docs/dem.md, stop 29).
  std::vector<std::unique_ptr<PairBatch>> batches;
  std::vector<std::unique_ptr<PairBatch>> wall_batches;
  std::size_t contacts = 0;
  /// Each share's sums after its kick, a cache line each (two threads write them): the
  /// kinetic energy of its bodies, and its part of next_drift_bound, the largest
  /// |v + F dt/2m|² and the largest (|J| dt + |S|)/m of its sub-stepped bodies.
  struct alignas(64) ShareSums {
    double kinetic = 0.0, drift_v2 = 0.0, impulse_step = 0.0;
  };
  std::vector<ShareSums> share_sums;
  TeamTuner tuner;
  /// Threads for this step's parallel loops (≤ threads; the shares stay `threads`).
  int team_size(int threads) { return tuner.size(threads); }
  /// Share t's marks: the force pass whose contacts it has finished writing to tf[t], tt[t],
  /// and (a drift in the force pass) whose drift of its bodies it has finished.
  std::unique_ptr<DoneMark[]> contacts_done, drift_done;
  int contacts_done_size = 0;
  int force_pass = 0;
  /// The contact loop's shares: thread t evaluates the pairs and walls of elements
  /// [first[t], first[t+1]) and writes forces to elements [first[t], written_end[t]) only
  /// (its own and their partners j > i), so it clears and the reduction reads just those.
  /// Shares of equal work, in units of a listed pair that is apart (the distance test, a
  /// few ns): kContactWork per pair in contact at the build (gather, kernel, scatter),
  /// kSphereWork per plain sphere and kClumpWork per clump element (integration and
  /// records), kWallWork per wall candidate (the candidate test and a kernel lane), so
  /// that neither the compressed floor layer of a bed nor a share with more bodies leaves
  /// the other thread waiting. Counts, not timings: the same state and thread count give
  /// the same shares and sums, bit for bit.
  struct Partition {
    int threads = 0;
    long build = -1;  // stats.neighbour_builds it was made for
    std::vector<int> first, written_end;
    std::vector<int> drift_first;  // bodies: the drift's shares (see drift_share)
    /// Per share: its rows before own_end[t] list no partner of a later share (so a
    /// drift in the force pass evaluates them before the later shares have drifted); made
    /// by own_rows() with the shares and after a load (it is not saved in checkpoints).
    std::vector<int> own_end;
  };
  static constexpr long kContactWork = 8, kSphereWork = 4, kClumpWork = 16, kWallWork = 12;
  Partition part;

  // ---- energy-surge check ------------------------------------------------------------
  // Energy-surge check, every step: kinetic energy may not grow by more than kSurgeFactor
  // over its value kSurgeWindow steps earlier, unless it stays below the run's natural
  // scale M (|g| 10 r_max + v²) (v: the largest prescribed body or wall speed).
  static constexpr int kSurgeWindow = 16;
  static constexpr double kSurgeFactor = 1e3;
  std::array<double, kSurgeWindow> kinetic_history{};
  double kinetic_now = 0.0;  // summed by the final half kick

  // ---- set-up, bodies, neighbours, the step (simulation.cpp) -------------------------
  void setup();
  int append_body(const Particle& p);
  /// Removes the bodies flagged in `gone`, keeping the order of the rest.
  void remove_bodies(const std::vector<char>& gone);
  /// Keeps the bodies `order` lists (old indices), in that order, with their elements and
  /// contact memories; the next neighbour build carries the pair histories over.
  void reorder_bodies(const std::vector<int>& order);
  /// Bodies in the order of the cells of their centres (z, then y, then x), so that
  /// neighbours are near in memory and each thread's share is a slab of the bed.
  void sort_bodies_spatially();
  /// For every current element, its row in the neighbour list (−1: added since the build).
  std::vector<int> listed_rows() const;
  static constexpr long kSortEvery = 20;    // neighbour builds between spatial sorts
  static constexpr std::size_t kSortMin = 1000;  // fewer bodies are not sorted
  void remove_escaped();
  void rebuild();
  bool needs_rebuild() const;
  double energy_scale() const;
  void check_energy_surge();
  void step();

  // ---- integration (integration.cpp) -------------------------------------------------
  void refresh_body_constants();
  /// Predicted velocities of body i and the records of its elements (positions current).
  void refresh_records(int i, const Eigen::Matrix3d* R = nullptr);  // R: b.q[i]'s matrix, if at hand
  void refresh_all_records();
  /// First half kick and drift in one pass over the bodies (x, q and element positions at
  /// t + dt, then the element records for the force loop). Throws if a body's state is no
  /// longer finite.
  void kick_and_drift();
  void drift_bodies(int blo, int bhi, bool track, double& disp2, long& bad);
  /// After a drift: max_disp2, and a non-finite state is an error (at: the time it was
  /// drifted to).
  void finish_drift(double disp2, long bad, double at);
  /// Whether the next step can drift inside the force pass (compute_forces' `drift`):
  /// nothing can happen between the drift and the forces — no body leaves the domain, no
  /// factory acts, no neighbour list or share is remade — which the last final kick's bound
  /// on the coming drift (next_drift_bound) shows beforehand. The step's result is the same
  /// either way, bit for bit.
  bool drift_in_force_pass() const;
  bool walls_moved_since_build(double at) const;
  /// Sphere bodies [lo, hi) of one run (their elements are consecutive too).
  SphereRun sphere_run(int lo, int hi, bool track);
  /// The other accelerations a sub-stepped normal contact sees (its elements' bodies' over
  /// the last step; plain spheres).
  BodyAccelerations body_accelerations() const {
    return {e.body.data(), b.force.data(), b.impulse.data(), inv_mass.data(), 1.0 / dt};
  }

  // ---- contacts (pair_contacts.cpp, wall_contacts.cpp) and the force pass --------------
  struct Sink {
    Eigen::Vector3d* F;
    Eigen::Vector3d* T;
    std::vector<ImpulseEntry>* impulses;  // sub-stepped normal contacts' impulses and displacement effects
    std::size_t contacts = 0;
    double limit = 0.0;  // max_overlap
    double worst = 0.0;  // largest overlap/radius seen beyond the limit
    void overlap(double delta, double r) {
      if (delta > limit * r) worst = std::max(worst, delta / r);
    }
    void impulse(int k, const Eigen::Vector3d& J, const Eigen::Vector3d& P) { impulses->push_back({k, J, P}); }
  };
  /// Appends to `out`.
  void collect_pairs(int begin, int end, std::vector<PairRef>& out) const;
  void pair_contacts(const PairRef* pairs, std::size_t np, Sink& sink, PairBatch& pb, const PairLaw* uniform);

  /// Wall contacts waiting for the wall kernel (see hertz_mindlin_wall_batch): lanes of
  /// element i, the wall's unit normal towards it, the centre's distance to the wall, the
  /// wall's velocity at the contact point and its spin (for rolling friction), the pair
  /// law, the spring ξ and, for a JKR law, the normal state; `tag` says where the history
  /// goes back. The law goes per lane (wall materials differ
  /// from the particles'); `arms`: some lanes may be clump elements; `cohesive`: some lanes
  /// are JKR.
  struct WallLanes {
    WallLanes(PairBatch& batch, bool has_arms) : pb(&batch), arms(has_arms) { batch.uniform_law = nullptr; }
    PairBatch* pb;
    bool arms;
    bool cohesive = false;
    int n = 0;
    int lane_i[PairBatch::kSize];
    long tag[PairBatch::kSize];
    ContactHistory history[PairBatch::kSize];  ///< ξ is the kernel's; the JKR bond and its root
  };
  void build_plane_candidates();
  void list_wall_elements();
  void add_wall_lane(WallLanes& w, int i, const Eigen::Vector3d& normal, double gap, const Eigen::Vector3d& wall_v,
                     const Eigen::Vector3d& wall_w, const PairLaw& law, const ContactHistory& h, long tag,
                     bool ongoing) const;
  template <class Done>
  void flush_wall_lanes(WallLanes& w, Sink& sink, Done&& done) const;
  void plane_contacts(int begin, int end, Sink& sink, PairBatch& pb);
  void mesh_contacts(int begin, int end, Sink& sink, PairBatch& pb, std::vector<MeshTouch>& touches,
                     std::vector<MeshContactMemory>& old);

  void partition_contacts(int threads);
  std::array<int, 2> body_share(int tid, int nth) const;
  std::array<int, 2> drift_share(int tid, int nth) const;
  void own_rows();
  /// `drift`: the step's first half kick and drift first, each share's bodies by its own
  /// thread (drift_in_force_pass()).
  void compute_forces(bool predicted = false, double kick = 0.0, bool drift = false);
  /// Share tid's bodies [blo, bhi): the previous pass's impulses cleared, then the
  /// sub-stepped contacts of shares 0…tid (the only ones that write to them) added in share
  /// order into b.impulse and b.shift; the bodies into t_impulse_bodies[tid].
  void gather_impulses(int tid, int blo, int bhi);

  // ---- factories (factories.cpp) -----------------------------------------------------
  void run_factories();
  double next_body_mass(std::size_t f) const;
  /// Whether run_factories() would leave factory f as it is at time `at` and step `step`
  /// (not due, or done; false when unsure).
  bool factory_idle(std::size_t f, double at, long step) const;

  // ---- small helpers the hot loops inline --------------------------------------------

  /// v becomes v[order[0]], v[order[1]], … (in blocks of `stride` entries).
  template <class T>
  static void permute(std::vector<T>& v, const std::vector<int>& order, std::size_t stride = 1) {
    std::vector<T> out;
    out.reserve(order.size() * stride);
    for (int k : order)
      for (std::size_t s = 0; s < stride; ++s) out.push_back(std::move(v[k * stride + s]));
    v.swap(out);
  }

  int body_end(int i) const {
    return i + 1 < static_cast<int>(b.size()) ? body_first[i + 1] : static_cast<int>(e.size());
  }

  // ---- forces ------------------------------------------------------------------------
  /// Calls sphere(lo, hi) for the parts of the sphere runs among the bodies [blo, bhi) and
  /// general(i) for each other body among them.
  template <class SphereFn, class GeneralFn>
  void for_each_body(int blo, int bhi, SphereFn&& sphere, GeneralFn&& general) const {
    for (const auto& [first, last] : sphere_runs) {
      const int lo = std::max(first, blo), hi = std::min(last, bhi);
      if (lo < hi) sphere(lo, hi);
    }
    for (auto it = std::lower_bound(general_bodies.begin(), general_bodies.end(), blo);
         it != general_bodies.end() && *it < bhi; ++it)
      general(*it);
  }

  /// The one thread that wrote elements [k0, k1) if no other wrote any of them, else −1.
  int sole_writer(int k0, int k1) const {
    int only = -1;
    for (int th = 0; th < part.threads && part.first[th] < k1; ++th) {
      if (part.written_end[th] <= k0) continue;  // wrote none of them
      if (only >= 0 || part.first[th] > k0 || part.written_end[th] < k1) return -1;
      only = th;
    }
    return only;
  }

  /// Σ over the threads that wrote element k of buf[thread][k], in thread order.
  Eigen::Vector3d thread_sum(const std::vector<std::vector<Eigen::Vector3d>>& buf, int k) const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int th = 0; th < part.threads && part.first[th] <= k; ++th)
      if (k < part.written_end[th]) sum += buf[th][k];
    return sum;
  }

  /// World angular velocity from angular momentum: ω = R I⁻¹ Rᵀ L.
  [[gnu::always_inline]] Eigen::Vector3d omega_of(int i, const Eigen::Quaterniond& q, const Eigen::Vector3d& L) const {
    if (shape_is_sphere[b.shape[i]]) return L * inv_inertia[i].x();
    return omega_of(i, q.toRotationMatrix(), L);
  }
  /// The same with the rotation matrix R of the orientation already at hand.
  [[gnu::always_inline]] Eigen::Vector3d omega_of(int i, const Eigen::Matrix3d& R, const Eigen::Vector3d& L) const {
    if (shape_is_sphere[b.shape[i]]) return L * inv_inertia[i].x();
    return R * (R.transpose() * L).cwiseProduct(inv_inertia[i]);
  }
  Eigen::Vector3d omega_of(int i, const Eigen::Quaterniond& q) const { return omega_of(i, q, b.L[i]); }

  /// Half kick: v += F h/m, L += τ h, ω from L.
  void kick_body(int i, double h) {
    b.v[i] += b.force[i] * (h * inv_mass[i]);
    b.L[i] += b.torque[i] * h;
    b.omega[i] = omega_of(i, b.q[i]);
  }

  /// Translational + rotational kinetic energy of body i [J].
  double body_kinetic_energy(std::size_t i) const {
    return 0.5 * b.mass[i] * b.v[i].squaredNorm() + 0.5 * b.omega[i].dot(b.L[i]);
  }
};

}  // namespace pb::dem
