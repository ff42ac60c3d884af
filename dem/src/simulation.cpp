// The DEM engine: velocity-Verlet (kick–drift–kick) translation, angular momentum with a
// midpoint quaternion update for rigid clumps, Hertz–Mindlin/JKR contacts between element
// spheres, plane and triangle-mesh walls, factories, domain removal and checkpoints.
#include "pb/dem/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "mesh_wall.hpp"
#include "neighbour_list.hpp"
#include "element_records.hpp"
#include "pair_batch.hpp"
#include "rotation.hpp"
#include "sphere_integrator.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/dem/contact_law.hpp"

namespace pb::dem {
namespace {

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
  long key;  ///< (mesh wall index << 32) | triangle
  ContactHistory history;
};

/// A listed pair: element i and its index k in the neighbour list.
struct PairRef {
  int i, k;
};

/// Below this many elements/bodies a loop runs on one thread (fork/join costs more).
constexpr std::size_t kParallelMin = 512;

struct FactoryState {
  long inserted = 0;
  double mass = 0.0;
  long next_attempt_step = 0;
};

}  // namespace

struct Simulation::Impl {
  Scenario sc;
  double dt = 0.0, t = 0.0;
  long step_index = 0;
  RunStats stats;
  BodyState b;
  ElementState e;
  std::vector<int> e_local;       // element index within its shape
  std::vector<int> body_first;    // first element of each body (elements of a body are contiguous)
  long next_id = 0;

  std::vector<PlaneWall> planes;
  std::vector<MeshWall> meshes;
  NeighbourList nl;
  double skin = 0.0, reach = 0.0;
  std::vector<ContactHistory> plane_history;              // element × plane
  std::vector<std::uint8_t> plane_active;                 // element × plane: history in use
  std::vector<std::vector<int>> mesh_candidates;          // element → (mesh << 24 | tri) keys; see below
  std::vector<std::vector<MeshContactMemory>> mesh_memory;
  std::vector<Eigen::Vector3d> mesh_ref_disp;
  std::vector<int> plane_cand_offset, plane_cand;         // element → planes within reach (CSR)
  std::vector<Eigen::Vector3d> plane_ref_disp;            // plane displacements at the last build
  bool rebuild_needed = true;
  bool bodies_changed = false;  // bodies added/removed since the last drift
  std::vector<int> pending_new_to_old;

  std::vector<FactoryState> factories;
  std::mt19937_64 rng;
  std::vector<char> shape_is_sphere;  // one element at the centroid: isotropic inertia, no lever arms

  std::vector<std::vector<Eigen::Vector3d>> tf, tt;  // per-thread force/torque buffers
  std::vector<std::vector<PairRef>> pair_refs;       // per-thread pairs in contact this step
  std::vector<std::unique_ptr<PairBatch>> batches;   // per-thread SoA batch for the pair kernel
  std::vector<std::unique_ptr<PairBatch>> wall_batches;  // and for the wall kernel
  std::size_t contacts = 0;
  /// Thread t's mark: the force pass whose contacts it has finished writing to tf[t], tt[t].
  struct alignas(64) DoneMark {
    std::atomic<long> pass{0};
  };
  std::unique_ptr<DoneMark[]> contacts_done;
  int contacts_done_size = 0;
  long force_pass = 0;

  // ---- set-up ----------------------------------------------------------------------
  void setup() {
    sc.check();
    dt = resolve_time_step(sc);
    rng.seed(sc.seed);
    double rmax = 0.0, jkr = 0.0;
    for (const auto& s : sc.shapes) rmax = std::max(rmax, s.max_radius());
    for (std::size_t a = 0; a < sc.materials.size(); ++a)
      for (std::size_t c = 0; c < sc.materials.size(); ++c)
        if (sc.materials.has_pair(a, c) && sc.materials.law(a, c).gamma > 0.0)
          jkr = std::max(jkr, -jkr_break_overlap(rmax / 2, sc.materials.law(a, c).E_star, sc.materials.law(a, c).gamma));
    skin = 0.25 * rmax;
    reach = skin + 1.5 * jkr;
    for (int w = 0; w < static_cast<int>(sc.walls.size()); ++w) {
      const auto& wall = sc.walls[w];
      if (wall.kind == Wall::Kind::plane) {
        planes.push_back({w, wall.material, wall.point, wall.normal.normalized()});
      } else if (wall.kind == Wall::Kind::cylinder) {
        planes.push_back({w, wall.material, wall.point, wall.normal.normalized(), wall.radius});
      } else if (wall.kind == Wall::Kind::box) {
        for (int d = 0; d < 3; ++d) {
          Eigen::Vector3d n = Eigen::Vector3d::Zero();
          n[d] = 1.0;
          planes.push_back({w, wall.material, wall.min, n});
          planes.push_back({w, wall.material, wall.max, -n});
        }
      } else {
        meshes.push_back({w, TriangleGrid(wall.mesh, 2.0 * (rmax + skin))});
      }
    }
    mesh_ref_disp.assign(meshes.size(), Eigen::Vector3d::Zero());
    for (const auto& sh : sc.shapes)
      shape_is_sphere.push_back(sh.spheres.size() == 1 && sh.spheres[0].centre.norm() == 0.0 &&
                                sh.inertia.minCoeff() == sh.inertia.maxCoeff());
    factories.resize(sc.factories.size());
    for (const auto& p : sc.particles) append_body(p);
    pending_new_to_old.clear();
    rebuild();
    compute_forces();
  }

  // ---- bodies ----------------------------------------------------------------------
  int append_body(const Particle& p) {
    const Shape& s = sc.shapes[p.shape];
    const double rho = sc.materials.material(p.material).density;
    b.id.push_back(next_id++);
    b.shape.push_back(p.shape);
    b.material.push_back(p.material);
    b.x.push_back(p.position);
    b.v.push_back(p.velocity);
    b.q.push_back(p.orientation.normalized());
    b.mass.push_back(rho * s.volume);
    b.inertia.push_back(rho * s.inertia);
    const Eigen::Matrix3d R = b.q.back().toRotationMatrix();
    b.omega.push_back(p.angular_velocity);
    b.L.push_back(R * (rho * s.inertia).asDiagonal() * R.transpose() * p.angular_velocity);
    b.force.push_back(b.mass.back() * sc.gravity);
    b.torque.push_back(Eigen::Vector3d::Zero());
    body_first.push_back(static_cast<int>(e.size()));
    for (int k = 0; k < static_cast<int>(s.spheres.size()); ++k) {
      e.body.push_back(static_cast<int>(b.size()) - 1);
      e.x.push_back(p.position + R * s.spheres[k].centre);
      e.r.push_back(s.spheres[k].radius);
      e_local.push_back(k);
      plane_history.insert(plane_history.end(), planes.size(), ContactHistory{});
      plane_active.insert(plane_active.end(), planes.size(), 0);
      mesh_memory.emplace_back();
      mesh_candidates.emplace_back();
    }
    rebuild_needed = true;
    bodies_changed = true;
    derived_stale = true;
    return static_cast<int>(b.size()) - 1;
  }

  /// Keeps the entries of v whose flag in `keep` is set (stride: entries per flag).
  template <class T>
  static void compact(std::vector<T>& v, const std::vector<char>& keep, std::size_t stride = 1) {
    std::size_t out = 0;
    for (std::size_t k = 0; k < keep.size(); ++k)
      if (keep[k])
        for (std::size_t s = 0; s < stride; ++s) v[out++] = std::move(v[k * stride + s]);
    v.resize(out);
  }

  /// Removes the bodies flagged in `gone`, keeping the order of the rest.
  void remove_bodies(const std::vector<char>& gone) {
    std::vector<char> keep_body(b.size()), keep_elem(e.size());
    for (std::size_t i = 0; i < b.size(); ++i) keep_body[i] = !gone[i];
    for (std::size_t k = 0; k < e.size(); ++k) keep_elem[k] = !gone[e.body[k]];
    // Renumber: new body and element indices, and the element map for history transfer.
    std::vector<int> new_body(b.size(), -1), new_to_old;
    int nbodies = 0;
    for (std::size_t i = 0; i < b.size(); ++i)
      if (keep_body[i]) new_body[i] = nbodies++;
    for (std::size_t k = 0; k < e.size(); ++k)
      if (keep_elem[k]) new_to_old.push_back(static_cast<int>(k));
    for (auto* v : {&b.shape, &b.material}) compact(*v, keep_body);
    for (auto* v : {&b.x, &b.v, &b.omega, &b.L, &b.inertia, &b.force, &b.torque}) compact(*v, keep_body);
    compact(b.id, keep_body);
    compact(b.q, keep_body);
    compact(b.mass, keep_body);
    compact(body_first, keep_body);
    compact(e.body, keep_elem);
    compact(e.x, keep_elem);
    compact(e.r, keep_elem);
    compact(e_local, keep_elem);
    compact(plane_history, keep_elem, planes.size());
    compact(plane_active, keep_elem, planes.size());
    compact(mesh_memory, keep_elem);
    compact(mesh_candidates, keep_elem);
    for (auto& body : e.body) body = new_body[body];
    for (std::size_t i = 0, first = 0; i < b.size(); ++i) {
      body_first[i] = static_cast<int>(first);
      first += sc.shapes[b.shape[i]].spheres.size();
    }
    pending_new_to_old = std::move(new_to_old);
    rebuild_needed = true;
    bodies_changed = true;
    derived_stale = true;
  }

  // ---- neighbours --------------------------------------------------------------------
  void rebuild() {
    std::vector<int> map = pending_new_to_old;
    if (map.empty()) {
      map.resize(e.size());
      const int known = static_cast<int>(nl.offset.empty() ? 0 : nl.offset.size() - 1);
      for (int i = 0; i < static_cast<int>(e.size()); ++i) map[i] = i < known ? i : -1;
    }
    nl.build(e.x, e.r, e.body, reach, map);
    pending_new_to_old.clear();
    // Mesh candidates: triangles within r + reach of each element.
    for (std::size_t m = 0; m < meshes.size(); ++m) mesh_ref_disp[m] = sc.walls[meshes[m].wall].motion.displacement(t);
#pragma omp parallel
    {
      std::vector<int> tris;
#pragma omp for schedule(dynamic, 256)
      for (int i = 0; i < static_cast<int>(e.size()); ++i) {
        auto& cand = mesh_candidates[i];
        cand.clear();
        for (std::size_t m = 0; m < meshes.size(); ++m) {
          const Eigen::Vector3d p = e.x[i] - mesh_ref_disp[m];
          const TriMesh& mesh = sc.walls[meshes[m].wall].mesh;
          meshes[m].grid.query(p, e.r[i] + reach, tris);
          for (int f : tris)
            if ((closest_point_on_triangle(mesh, f, p).point - p).norm() < e.r[i] + reach)
              cand.push_back(static_cast<int>(m << 24) | f);
        }
      }
    }
    build_plane_candidates();
    list_wall_elements();
    ++stats.neighbour_builds;
    rebuild_needed = false;
    max_disp2 = 0.0;
  }

  /// Planes (and cylinders) within r + reach of each element at this build, as CSR rows;
  /// a plane history left in use by an element now out of reach is ended (it cannot be
  /// touching: the reach covers the skin and the JKR break distance).
  void build_plane_candidates() {
    const int ne = static_cast<int>(e.size());
    plane_ref_disp.resize(planes.size());
    for (std::size_t p = 0; p < planes.size(); ++p) plane_ref_disp[p] = sc.walls[planes[p].wall].motion.displacement(t);
    plane_cand_offset.assign(ne + 1, 0);
    plane_cand.clear();
    Eigen::Vector3d n;
    for (int i = 0; i < ne; ++i) {
      for (std::size_t p = 0; p < planes.size(); ++p) {
        const std::size_t slot = i * planes.size() + p;
        if (planes[p].gap(e.x[i], planes[p].point + plane_ref_disp[p], n) < e.r[i] + reach) {
          plane_cand.push_back(static_cast<int>(p));
        } else if (plane_active[slot]) {
          plane_history[slot] = ContactHistory{};
          plane_active[slot] = 0;
        }
      }
      plane_cand_offset[i + 1] = static_cast<int>(plane_cand.size());
    }
  }

  /// Elements with a wall within reach at the last build, or a mesh contact memory: the
  /// only ones the wall loop visits (in a bed, most elements touch no wall).
  std::vector<int> wall_elements;
  void list_wall_elements() {
    wall_elements.clear();
    for (int i = 0; i < static_cast<int>(e.size()); ++i)
      if (plane_cand_offset[i + 1] > plane_cand_offset[i] || !mesh_candidates[i].empty() || !mesh_memory[i].empty())
        wall_elements.push_back(i);
  }

  bool needs_rebuild() const {
    if (rebuild_needed) return true;
    if (max_disp2 > 0.25 * skin * skin) return true;  // an element moved more than skin/2
    // A wall that moved half a skin since the build (its candidates were found at its old place).
    auto moved = [&](int wall, const Eigen::Vector3d& at_build) {
      return (sc.walls[wall].motion.displacement(t) - at_build).norm() > 0.5 * skin;
    };
    for (std::size_t m = 0; m < meshes.size(); ++m)
      if (moved(meshes[m].wall, mesh_ref_disp[m])) return true;
    for (std::size_t p = 0; p < planes.size(); ++p)
      if (moved(planes[p].wall, plane_ref_disp[p])) return true;
    return false;
  }

  // ---- per-step element records ------------------------------------------------------
  // Velocities at the force evaluation time t+dt, predicted from the half-step values with
  // the previous forces (second-order accurate damping; plain half-step velocities bias
  // strongly damped impacts by several per cent), copied with everything else a contact
  // needs into one record per element (xr, kin), so the pair loop reads two records per
  // pair instead of a dozen body arrays.
  std::vector<ElementPos> xr;
  std::vector<ElementKin> kin;
  std::vector<int> elem_material;            // per element: its body's material
  std::vector<int> elem_has_arm;             // per element: 1 for a clump element (int: see collect_pairs)
  std::vector<Eigen::Vector3d> elem_arm;     // per element: centre − body centre (clumps; refreshed each step)
  std::vector<double> inv_mass;              // per body
  std::vector<Eigen::Vector3d> inv_inertia;  // per body, principal
  bool derived_stale = true;                 // bodies added/removed/loaded since the last refresh
  double max_disp2 = 0.0;                    // largest squared element displacement since the build

  std::vector<std::array<int, 2>> sphere_runs;  // [first, last) runs of consecutive plain sphere bodies
  std::vector<int> general_bodies;              // the other bodies (clumps)
  int single_material = -1;                     // the material of every body, or −1 (mixed)

  void refresh_body_constants() {
    inv_mass.resize(b.size());
    inv_inertia.resize(b.size());
    sphere_runs.clear();
    general_bodies.clear();
    single_material = b.size() ? b.material[0] : -1;
    for (int m : b.material)
      if (m != single_material) single_material = -1;
    for (int i = 0; i < static_cast<int>(b.size()); ++i) {
      inv_mass[i] = 1.0 / b.mass[i];
      inv_inertia[i] = b.inertia[i].cwiseInverse();
      if (!shape_is_sphere[b.shape[i]]) general_bodies.push_back(i);
      else if (!sphere_runs.empty() && sphere_runs.back()[1] == i) ++sphere_runs.back()[1];
      else sphere_runs.push_back({i, i + 1});
    }
    xr.resize(e.size());
    kin.resize(e.size());
    elem_material.resize(e.size());
    elem_arm.assign(e.size(), Eigen::Vector3d::Zero());
    elem_has_arm.resize(e.size());
    for (int k = 0; k < static_cast<int>(e.size()); ++k) {
      elem_material[k] = b.material[e.body[k]];
      elem_has_arm[k] = !shape_is_sphere[b.shape[e.body[k]]];
    }
    // A sphere's constant record field, once (the sphere integrator writes only what changes).
    for (const auto& [first, last] : sphere_runs)
      for (int i = first; i < last; ++i) kin[body_first[i]].m = b.mass[i];
    derived_stale = false;
  }

  /// Predicted velocities of body i and the records of its elements (positions current).
  void refresh_records(int i, const Eigen::Matrix3d* R = nullptr) {  // R: b.q[i]'s matrix, if at hand
    const Eigen::Vector3d v = b.v[i] + b.force[i] * (0.5 * dt * inv_mass[i]);
    const Eigen::Vector3d L = b.L[i] + 0.5 * dt * b.torque[i];
    const bool sphere = shape_is_sphere[b.shape[i]];
    const Eigen::Vector3d w = R ? omega_of(i, *R, L) : omega_of(i, b.q[i], L);
    // |L| at the force time over dt (for a sphere I|ω|, as the sphere integrator computes it)
    const double cap = (sphere ? w.norm() * b.inertia[i].x() : L.norm()) / dt;
    const int first = body_first[i];
    const int last = sphere ? first + 1 : body_end(i);
    for (int k = first; k < last; ++k) {
      xr[k] = {e.x[k].x(), e.x[k].y(), e.x[k].z(), e.r[k]};
      ElementKin& r = kin[k];
      elem_arm[k] = sphere ? Eigen::Vector3d::Zero() : Eigen::Vector3d(e.x[k] - b.x[i]);
      r.v = sphere ? v : Eigen::Vector3d(v + w.cross(elem_arm[k]));
      r.w = w;
      r.m = b.mass[i];
      r.roll_cap = cap;
    }
  }

  void refresh_all_records() {
    if (derived_stale) refresh_body_constants();
#pragma omp parallel for schedule(static) if (b.size() > kParallelMin)
    for (int i = 0; i < static_cast<int>(b.size()); ++i) refresh_records(i);
  }

  int body_end(int i) const {
    return i + 1 < static_cast<int>(b.size()) ? body_first[i + 1] : static_cast<int>(e.size());
  }

  // ---- forces ------------------------------------------------------------------------
  /// Distance from the body's centre to the contact point on element k at `lever` (element
  /// centre to contact point) along −n: no square root for a plain sphere.
  double body_lever(int k, double lever, const Eigen::Vector3d& n) const {
    return elem_has_arm[k] ? (elem_arm[k] - lever * n).norm() : lever;
  }

  /// Accumulators of one thread: force and torque (about the element centre) per element.
  struct Sink {
    Eigen::Vector3d* F;
    Eigen::Vector3d* T;
    std::size_t contacts = 0;
    double limit = 0.0;  // max_overlap
    double worst = 0.0;  // largest overlap/radius seen beyond the limit
    void overlap(double delta, double r) {
      if (delta > limit * r) worst = std::max(worst, delta / r);
    }
  };

  /// One contact between element i and a wall (plane, cylinder or mesh triangle) moving at
  /// `wall_v`; n points from the wall to i. Adds to fi/ti; false if not in contact.
  bool wall_contact(int i, const Eigen::Vector3d& n, double delta, const Eigen::Vector3d& wall_v, const PairLaw& law,
                    ContactHistory& h, Eigen::Vector3d& fi, Eigen::Vector3d& ti, Sink& sink) const {
    const ElementPos& pi = xr[i];
    const ElementKin& ki = kin[i];
    const double li = pi.r - 0.5 * delta;
    const ContactKinematics k{n, delta, pi.r, ki.m, ki.v - li * ki.w.cross(n) - wall_v};
    const ContactResult c = evaluate_contact(law, k, dt, h);
    if (!c.active) return false;
    ++sink.contacts;
    sink.overlap(delta, pi.r);
    fi += c.force;
    ti -= li * n.cross(c.force);
    if (law.mu_r > 0.0)
      ti += rolling_torque(law.mu_r, c.fn_magnitude, body_lever(i, li, n), spin_direction(ki.w), ki.roll_cap);
    return true;
  }

  /// Listed pairs of elements [begin, end) that touch or carry a history in use (pass 1 of
  /// the contact loop): a branch-free filter, so that the evaluation loop that follows is not
  /// broken by a mispredicted branch for every listed pair that is apart.
  void collect_pairs(int begin, int end, std::vector<PairRef>& out) const {
    out.resize(nl.offset[end] - nl.offset[begin]);
    // Raw pointers: the compiler may then keep them in registers (a byte store could alias
    // a vector's own pointers, so operator[] reloads them).
    const ElementPos* __restrict x = xr.data();
    const int* __restrict offset = nl.offset.data();
    const int* __restrict partner = nl.j.data();
    const std::uint8_t* __restrict active = nl.active.data();
    PairRef* __restrict o = out.data();
    std::size_t n = 0;
    for (int i = begin; i < end; ++i) {
      const ElementPos pi = x[i];
      for (int k = offset[i], stop = offset[i + 1]; k < stop; ++k) {
        const ElementPos& pj = x[partner[k]];
        const double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z, sum_r = pi.r + pj.r;
        o[n] = {i, k};
        n += (dx * dx + dy * dy + dz * dz < sum_r * sum_r) | (active[k] != 0);
      }
    }
    out.resize(n);
  }

  /// Adds one pair contact to the thread's sums: the force f on i and −f on j, the torques
  /// about the element centres (−l n × f on both, l = r − δ/2 from centre to contact point),
  /// and rolling friction on both.
  void add_pair_contact(int i, int j, const Eigen::Vector3d& f, const Eigen::Vector3d& nxf, const Eigen::Vector3d& n,
                        double li, double lj, double fn, const PairLaw& law, Sink& sink) const {
    sink.F[i] += f;
    sink.T[i] -= li * nxf;
    sink.F[j] -= f;
    sink.T[j] -= lj * nxf;
    if (law.mu_r > 0.0) {
      sink.T[i] += rolling_torque(law.mu_r, fn, body_lever(i, li, n), spin_direction(kin[i].w), kin[i].roll_cap);
      sink.T[j] += rolling_torque(law.mu_r, fn, body_lever(j, lj, -n), spin_direction(kin[j].w), kin[j].roll_cap);
    }
  }

  /// Contact of listed pair k (elements i < j): force on i, −force on j, torques about the
  /// element centres, rolling friction on both.
  void pair_contact(int i, int k, Sink& sink) {
    const int j = nl.j[k];
    const ElementPos& pi = xr[i];
    const ElementPos& pj = xr[j];
    const Eigen::Vector3d d(pi.x - pj.x, pi.y - pj.y, pi.z - pj.z);
    const double sum_r = pi.r + pj.r;
    const double d2 = d.squaredNorm();
    ContactHistory& h = nl.history[k];
    if (d2 >= sum_r * sum_r && !h.bonded) {  // separated: the history ends
      h = ContactHistory{};
      nl.active[k] = 0;
      return;
    }
    const ElementKin& ki = kin[i];
    const ElementKin& kj = kin[j];
    const PairLaw& law = sc.materials.law(elem_material[i], elem_material[j]);
    const double dist = std::sqrt(d2);
    const double delta = sum_r - dist;
    const Eigen::Vector3d n = d * (1.0 / dist);
    const double li = pi.r - 0.5 * delta, lj = pj.r - 0.5 * delta;  // centre → contact point
    const ContactKinematics c_kin{n, delta, pi.r * pj.r / sum_r, ki.m * kj.m / (ki.m + kj.m),
                                  ki.v - kj.v - (li * ki.w + lj * kj.w).cross(n)};
    const ContactResult c = evaluate_contact(law, c_kin, dt, h);
    nl.active[k] = c.active || h.bonded;
    if (!c.active) return;
    ++sink.contacts;
    sink.overlap(delta, std::min(pi.r, pj.r));
    add_pair_contact(i, j, c.force, n.cross(c.force), n, li, lj, c.fn_magnitude, law, sink);
  }

  /// Contacts of the collected pairs: Hertz–Mindlin pairs gathered into batches and
  /// evaluated by the vectorised kernel (forces, torques and rolling friction), JKR pairs one
  /// by one (pair_contact); the results added to the sums in the pairs' order. `uniform`:
  /// the one law of every pair when all bodies are of one material (no per-lane law).
  void pair_contacts(const std::vector<PairRef>& pairs, Sink& sink, PairBatch& pb, const PairLaw* uniform) {
    const ElementPos* __restrict x = xr.data();
    const ElementKin* __restrict ek = kin.data();
    const int* __restrict partner = nl.j.data();
    ContactHistory* __restrict hist = nl.history.data();
    std::uint8_t* __restrict active = nl.active.data();
    Eigen::Vector3d* __restrict F = sink.F;
    Eigen::Vector3d* __restrict T = sink.T;
    if (!uniform) pb.uniform_law = nullptr;
    else if (pb.uniform_law != uniform) pb.fill_law(*uniform);
    const bool arms = !general_bodies.empty();  // some elements belong to clumps
    const std::size_t np = pairs.size();
    for (std::size_t start = 0; start < np;) {
      int n = 0;
      int lane_i[PairBatch::kSize], lane_k[PairBatch::kSize];
      for (; start < np && n < PairBatch::kSize; ++start) {
        const int i = pairs[start].i, k = pairs[start].k, j = partner[k];
        const ElementKin& ki = ek[i];
        const ElementKin& kj = ek[j];
        const PairLaw& law = uniform ? *uniform : sc.materials.law(elem_material[i], elem_material[j]);
        if (law.gamma > 0.0) {
          pair_contact(i, k, sink);
          continue;
        }
        const ElementPos& pi = x[i];
        const ElementPos& pj = x[j];
        lane_i[n] = i;
        lane_k[n] = k;
        pb.dx[n] = pi.x - pj.x, pb.dy[n] = pi.y - pj.y, pb.dz[n] = pi.z - pj.z;
        pb.ri[n] = pi.r, pb.rj[n] = pj.r, pb.mi[n] = ki.m, pb.mj[n] = kj.m;
        pb.dvx[n] = ki.v.x() - kj.v.x(), pb.dvy[n] = ki.v.y() - kj.v.y(), pb.dvz[n] = ki.v.z() - kj.v.z();
        pb.wix[n] = ki.w.x(), pb.wiy[n] = ki.w.y(), pb.wiz[n] = ki.w.z();
        pb.wjx[n] = kj.w.x(), pb.wjy[n] = kj.w.y(), pb.wjz[n] = kj.w.z();
        const Eigen::Vector3d& xi = hist[k].xi;
        pb.xix[n] = xi.x(), pb.xiy[n] = xi.y(), pb.xiz[n] = xi.z();
        pb.capi[n] = ki.roll_cap, pb.capj[n] = kj.roll_cap;
        if (arms) {
          pb.hasi[n] = elem_has_arm[i], pb.hasj[n] = elem_has_arm[j];
          if (elem_has_arm[i]) pb.aix[n] = elem_arm[i].x(), pb.aiy[n] = elem_arm[i].y(), pb.aiz[n] = elem_arm[i].z();
          if (elem_has_arm[j]) pb.ajx[n] = elem_arm[j].x(), pb.ajy[n] = elem_arm[j].y(), pb.ajz[n] = elem_arm[j].z();
        }
        if (!uniform) {
          pb.E_star[n] = law.E_star, pb.G_star[n] = law.G_star, pb.beta[n] = law.beta, pb.mu[n] = law.mu;
          pb.root_st_over_sn[n] = law.root_st_over_sn, pb.mu_r[n] = law.mu_r;
        }
        ++n;
      }
      if (hertz_mindlin_batch(pb, n, dt, sink.limit, arms) > 0)
        for (int c = 0; c < n; ++c)
          if (pb.touching[c] != 0.0) sink.overlap(pb.delta[c], std::min(pb.ri[c], pb.rj[c]));
      for (int c = 0; c < n; ++c) {
        const int i = lane_i[c], k = lane_k[c], j = partner[k];
        hist[k].xi = {pb.xix[c], pb.xiy[c], pb.xiz[c]};
        const bool touching = pb.touching[c] != 0.0;
        active[k] = touching;
        if (!touching) continue;
        ++sink.contacts;
        F[i] += Eigen::Vector3d(pb.fx[c], pb.fy[c], pb.fz[c]);
        F[j] -= Eigen::Vector3d(pb.fx[c], pb.fy[c], pb.fz[c]);
        T[i] += Eigen::Vector3d(pb.tix[c], pb.tiy[c], pb.tiz[c]);
        T[j] += Eigen::Vector3d(pb.tjx[c], pb.tjy[c], pb.tjz[c]);
      }
    }
  }

  /// Wall contacts waiting for the wall kernel (see hertz_mindlin_wall_batch): lanes of
  /// element i, the wall's unit normal towards it, the centre's distance to the wall, the
  /// wall's velocity, the pair law and the spring ξ; `tag` says where ξ goes back. The law
  /// goes per lane (wall materials differ from the particles'); `arms`: some lanes may be
  /// clump elements.
  struct WallLanes {
    WallLanes(PairBatch& batch, bool has_arms) : pb(&batch), arms(has_arms) { batch.uniform_law = nullptr; }
    PairBatch* pb;
    bool arms;
    int n = 0;
    int lane_i[PairBatch::kSize];
    long tag[PairBatch::kSize];
  };

  void add_wall_lane(WallLanes& w, int i, const Eigen::Vector3d& normal, double gap, const Eigen::Vector3d& wall_v,
                     const PairLaw& law, const Eigen::Vector3d& xi, long tag) const {
    PairBatch& pb = *w.pb;
    const int n = w.n++;
    const ElementKin& ki = kin[i];
    w.lane_i[n] = i;
    w.tag[n] = tag;
    pb.dx[n] = normal.x(), pb.dy[n] = normal.y(), pb.dz[n] = normal.z();
    pb.ri[n] = xr[i].r, pb.rj[n] = gap, pb.mi[n] = ki.m;
    const Eigen::Vector3d dv = ki.v - wall_v;
    pb.dvx[n] = dv.x(), pb.dvy[n] = dv.y(), pb.dvz[n] = dv.z();
    pb.wix[n] = ki.w.x(), pb.wiy[n] = ki.w.y(), pb.wiz[n] = ki.w.z();
    pb.xix[n] = xi.x(), pb.xiy[n] = xi.y(), pb.xiz[n] = xi.z();
    pb.capi[n] = ki.roll_cap;
    if (w.arms) {
      pb.hasi[n] = elem_has_arm[i];
      if (elem_has_arm[i]) pb.aix[n] = elem_arm[i].x(), pb.aiy[n] = elem_arm[i].y(), pb.aiz[n] = elem_arm[i].z();
    }
    pb.E_star[n] = law.E_star, pb.G_star[n] = law.G_star, pb.beta[n] = law.beta, pb.mu[n] = law.mu;
    pb.root_st_over_sn[n] = law.root_st_over_sn, pb.mu_r[n] = law.mu_r;
  }

  /// Evaluates the waiting lanes, hands each lane's ξ and contact state to
  /// done(tag, i, ξ, touching), and adds the forces and torques to the sums in lane order.
  template <class Done>
  void flush_wall_lanes(WallLanes& w, Sink& sink, Done&& done) const {
    PairBatch& pb = *w.pb;
    if (hertz_mindlin_wall_batch(pb, w.n, dt, sink.limit, w.arms) > 0)
      for (int c = 0; c < w.n; ++c)
        if (pb.touching[c] != 0.0) sink.overlap(pb.delta[c], pb.ri[c]);
    for (int c = 0; c < w.n; ++c) {
      const int i = w.lane_i[c];
      const bool touching = pb.touching[c] != 0.0;
      done(w.tag[c], i, Eigen::Vector3d(pb.xix[c], pb.xiy[c], pb.xiz[c]), touching);
      if (!touching) continue;
      ++sink.contacts;
      sink.F[i] += Eigen::Vector3d(pb.fx[c], pb.fy[c], pb.fz[c]);
      sink.T[i] += Eigen::Vector3d(pb.tix[c], pb.tiy[c], pb.tiz[c]);
    }
    w.n = 0;
  }

  /// Plane and cylinder wall contacts of the wall elements in [begin, end): Hertz–Mindlin
  /// contacts through the wall kernel, JKR ones one by one (wall_contact).
  void plane_contacts(int begin, int end, Sink& sink, PairBatch& pb) {
    if (planes.empty()) return;
    WallLanes w(pb, !general_bodies.empty());
    auto done = [&](long slot, int, const Eigen::Vector3d& xi, bool touching) {
      plane_history[slot].xi = xi;
      plane_active[slot] = touching;
    };
    for (auto it = std::lower_bound(wall_elements.begin(), wall_elements.end(), begin);
         it != wall_elements.end() && *it < end; ++it) {
      const int i = *it;
      const Eigen::Vector3d x(xr[i].x, xr[i].y, xr[i].z);
      for (int q = plane_cand_offset[i]; q < plane_cand_offset[i + 1]; ++q) {
        const int p = plane_cand[q];
        Eigen::Vector3d normal;
        const double gap = planes[p].gap(x, plane_origin[p], normal);
        const double delta = xr[i].r - gap;
        const std::size_t slot = i * planes.size() + p;
        if (delta <= 0.0) {  // apart: touch the history only if it is in use
          if (!plane_active[slot]) continue;
          if (!plane_history[slot].bonded) {
            plane_history[slot] = ContactHistory{};
            plane_active[slot] = 0;
            continue;
          }
        }
        const PairLaw& law = sc.materials.law(elem_material[i], planes[p].material);
        if (law.gamma > 0.0) {
          ContactHistory& h = plane_history[slot];
          const bool in = wall_contact(i, normal, delta, plane_velocity[p], law, h, sink.F[i], sink.T[i], sink);
          plane_active[slot] = in || h.bonded;
          continue;
        }
        add_wall_lane(w, i, normal, gap, plane_velocity[p], law, plane_history[slot].xi, static_cast<long>(slot));
        if (w.n == PairBatch::kSize) flush_wall_lanes(w, sink, done);
      }
    }
    if (w.n > 0) flush_wall_lanes(w, sink, done);
  }

  /// Triangle-mesh wall contacts of the wall elements in [begin, end): the touched faces,
  /// edges and vertices (resolve_mesh_touches), Hertz–Mindlin contacts through the wall
  /// kernel, JKR ones one by one; each element's contact memory rebuilt from the touching ones.
  void mesh_contacts(int begin, int end, Sink& sink, PairBatch& pb, std::vector<MeshTouch>& touches,
                     std::vector<MeshContactMemory>& old) {
    if (meshes.empty()) return;
    WallLanes w(pb, !general_bodies.empty());
    auto done = [&](long key, int i, const Eigen::Vector3d& xi, bool touching) {
      if (touching) mesh_memory[i].push_back({key, ContactHistory{xi, false}});
    };
    for (auto it = std::lower_bound(wall_elements.begin(), wall_elements.end(), begin);
         it != wall_elements.end() && *it < end; ++it) {
      const int i = *it;
      if (mesh_candidates[i].empty() && mesh_memory[i].empty()) continue;
      const ElementPos pi = xr[i];
      const Eigen::Vector3d x(pi.x, pi.y, pi.z);
      old.swap(mesh_memory[i]);  // this step's contacts are pushed as they are evaluated
      mesh_memory[i].clear();
      for (std::size_t m = 0; m < meshes.size(); ++m) {
        const Wall& wall = sc.walls[meshes[m].wall];
        const Eigen::Vector3d p = x - mesh_disp[m];
        touches.clear();
        for (int key : mesh_candidates[i]) {
          if (static_cast<std::size_t>(key >> 24) != m) continue;
          const int f = key & 0xFFFFFF;
          const ClosestPoint cp = closest_point_on_triangle(wall.mesh, f, p);
          const double dist = (p - cp.point).norm();
          if (dist < pi.r + reach && dist > 0.0) touches.push_back({f, cp, dist});
        }
        resolve_mesh_touches(wall.mesh, p, touches);
        const PairLaw& law = sc.materials.law(elem_material[i], wall.material);
        for (const auto& tch : touches) {
          const long key = (static_cast<long>(m) << 32) | tch.triangle;
          ContactHistory h;
          for (const auto& o : old)
            if (o.key == key) h = o.history;
          const double delta = pi.r - tch.distance;
          if (delta <= 0.0 && !h.bonded) continue;
          const Eigen::Vector3d n = (p - tch.cp.point) / tch.distance;
          if (law.gamma > 0.0) {
            if (wall_contact(i, n, delta, mesh_velocity[m], law, h, sink.F[i], sink.T[i], sink))
              mesh_memory[i].push_back({key, h});
            continue;
          }
          add_wall_lane(w, i, n, tch.distance, mesh_velocity[m], law, h.xi, key);
          if (w.n == PairBatch::kSize) flush_wall_lanes(w, sink, done);
        }
      }
    }
    if (w.n > 0) flush_wall_lanes(w, sink, done);
  }

  // This step's wall positions and velocities, computed once per step, not per element.
  std::vector<Eigen::Vector3d> plane_origin, plane_velocity, mesh_disp, mesh_velocity;

  /// The contact loop's shares: thread t evaluates the pairs and walls of elements
  /// [first[t], first[t+1]) and writes forces to elements [first[t], written_end[t]) only
  /// (its own and their partners j > i), so it clears and the reduction reads just those.
  /// Shares of equal work, in units of a listed pair that is apart (the distance test, a
  /// few ns): kContactWork per pair in contact at the build (gather, kernel, scatter),
  /// kSphereWork per plain sphere and kClumpWork per clump element (integration and
  /// records; measured on this engine), kWallWork per wall candidate (measured when wall
  /// contacts were scalar; now the candidate test and a kernel lane),
  /// so that neither the compressed floor layer of a bed nor a share with more bodies leaves
  /// the other thread waiting. Counts, not timings: the same state and thread count give
  /// the same shares and sums, bit for bit.
  struct Partition {
    int threads = 0;
    long build = -1;  // stats.neighbour_builds it was made for
    std::vector<int> first, written_end;
    std::vector<int> drift_first;  // bodies: the drift's shares (see drift_share)
  };
  static constexpr long kContactWork = 8, kSphereWork = 4, kClumpWork = 16, kWallWork = 12;
  Partition part;

  void partition_contacts(int threads) {
    const int ne = static_cast<int>(e.size());
    std::vector<long> work(ne + 1, 0);
    for (int i = 0; i < ne; ++i) {
      long touching = 0;
      for (int k = nl.offset[i]; k < nl.offset[i + 1]; ++k) touching += nl.active[k];
      work[i + 1] = work[i] + (nl.offset[i + 1] - nl.offset[i]) + kContactWork * touching +
                    (elem_has_arm[i] ? kClumpWork : kSphereWork) +
                    kWallWork * (plane_cand_offset[i + 1] - plane_cand_offset[i] + static_cast<long>(mesh_candidates[i].size()));
    }
    part.first.assign(threads + 1, ne);
    part.written_end.assign(threads, ne);
    for (int t = 0; t < threads; ++t)
      part.first[t] = static_cast<int>(std::lower_bound(work.begin(), work.end(), work[ne] * t / threads) - work.begin());
    part.first[0] = 0;
    for (int t = 0; t < threads; ++t) {
      int hi = part.first[t + 1];
      for (int i = part.first[t]; i < part.first[t + 1]; ++i)
        if (nl.offset[i + 1] > nl.offset[i]) hi = std::max(hi, nl.j[nl.offset[i + 1] - 1] + 1);  // rows are sorted
      part.written_end[t] = hi;
    }
    // The drift's shares: equal integration cost (kSphereWork per plain sphere, kClumpWork
    // per clump element), cut at body boundaries.
    const int nb = static_cast<int>(b.size());
    std::vector<long> drift(ne + 1, 0);
    for (int i = 0; i < ne; ++i) drift[i + 1] = drift[i] + (elem_has_arm[i] ? kClumpWork : kSphereWork);
    part.drift_first.assign(threads + 1, nb);
    part.drift_first[0] = 0;
    for (int t = 1; t < threads; ++t) {
      const long k = std::lower_bound(drift.begin(), drift.end(), drift[ne] * t / threads) - drift.begin();
      part.drift_first[t] = k >= ne ? nb : e.body[k];
    }
    part.threads = threads;
    part.build = stats.neighbour_builds;
  }

  /// Bodies [lo, hi) whose forces thread tid in a team of nth sums (and kicks): those of its
  /// share of the contact loop, whose forces are in its own cache and which no later thread
  /// writes to, or an equal split while there is no partition for this team and element count.
  std::array<int, 2> body_share(int tid, int nth) const {
    const int nb = static_cast<int>(b.size()), ne = static_cast<int>(e.size());
    if (part.threads != nth || part.first.back() != ne) return {nb * tid / nth, nb * (tid + 1) / nth};
    auto body_at = [&](int k) { return k >= ne ? nb : e.body[k]; };
    return {tid == 0 ? 0 : body_at(part.first[tid]), body_at(part.first[tid + 1])};
  }

  /// Bodies [lo, hi) that thread tid drifts: shares of equal integration cost. The drift is a
  /// phase of its own (the contact loop waits for all of it), so the contact shares, which
  /// give the thread with the floor's wall contacts fewer bodies, would leave the other
  /// thread drifting ~20 % longer. Which thread drifts a body does not change its result.
  std::array<int, 2> drift_share(int tid, int nth) const {
    const int nb = static_cast<int>(b.size()), ne = static_cast<int>(e.size());
    if (part.threads != nth || part.first.back() != ne || part.drift_first.back() != nb)
      return {nb * tid / nth, nb * (tid + 1) / nth};
    return {part.drift_first[tid], part.drift_first[tid + 1]};
  }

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

  /// Waits until `mark` (another thread's) holds `pass`: spinning, then yielding the core.
  static void wait_for_mark(const std::atomic<long>& mark, long pass) {
    for (int spin = 0; mark.load(std::memory_order_acquire) != pass; ++spin)
      if (spin >= 256) std::this_thread::yield();
  }

  /// Σ over the threads that wrote element k of buf[thread][k], in thread order.
  Eigen::Vector3d thread_sum(const std::vector<std::vector<Eigen::Vector3d>>& buf, int k) const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int th = 0; th < part.threads && part.first[th] <= k; ++th)
      if (k < part.written_end[th]) sum += buf[th][k];
    return sum;
  }

  /// `predicted`: the element records are already current (kick_and_drift made them).
  /// `kick` > 0: also the final half kick by `kick` of every body, in the same pass as its
  /// force sum (the forces are still in cache), with the kinetic energy into kinetic_now.
  void compute_forces(bool predicted = false, double kick = 0.0) {
    if (!predicted || derived_stale) refresh_all_records();
    plane_origin.resize(planes.size());
    plane_velocity.resize(planes.size());
    for (std::size_t p = 0; p < planes.size(); ++p) {
      const Motion& mo = sc.walls[planes[p].wall].motion;
      plane_origin[p] = planes[p].point + mo.displacement(t);
      plane_velocity[p] = mo.velocity_at(t);
    }
    mesh_disp.resize(meshes.size());
    mesh_velocity.resize(meshes.size());
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      const Motion& mo = sc.walls[meshes[m].wall].motion;
      mesh_disp[m] = mo.displacement(t);
      mesh_velocity[m] = mo.velocity_at(t);
    }
    const bool parallel = e.size() > kParallelMin;
    const int threads = parallel ? omp_get_max_threads() : 1;
    tf.resize(threads);
    tt.resize(threads);
    pair_refs.resize(threads);
    while (static_cast<int>(batches.size()) < threads) batches.push_back(std::make_unique<PairBatch>());
    while (static_cast<int>(wall_batches.size()) < threads) wall_batches.push_back(std::make_unique<PairBatch>());
    const int ne = static_cast<int>(e.size());
    if (part.threads != threads || part.build != stats.neighbour_builds) partition_contacts(threads);
    const PairLaw* uniform = single_material >= 0 ? &sc.materials.law(single_material, single_material) : nullptr;
    if (contacts_done_size < threads) {
      contacts_done = std::make_unique<DoneMark[]>(threads);
      contacts_done_size = threads;
    }
    const long pass = ++force_pass;
    std::size_t n_contacts = 0;
    double worst = 0.0, kinetic = 0.0;
#pragma omp parallel reduction(+ : n_contacts, kinetic) reduction(max : worst) if (parallel)
    {
      const int tid = omp_get_thread_num();
      const int begin = part.first[tid], end = part.first[tid + 1];
      tf[tid].resize(ne);
      tt[tid].resize(ne);
      std::fill(tf[tid].begin() + begin, tf[tid].begin() + part.written_end[tid], Eigen::Vector3d::Zero());
      std::fill(tt[tid].begin() + begin, tt[tid].begin() + part.written_end[tid], Eigen::Vector3d::Zero());
      Sink sink{tf[tid].data(), tt[tid].data()};
      sink.limit = sc.max_overlap;
      std::vector<MeshTouch> touches;
      std::vector<MeshContactMemory> memory;
      auto& pairs = pair_refs[tid];
      collect_pairs(begin, end, pairs);
      pair_contacts(pairs, sink, *batches[tid], uniform);
      plane_contacts(begin, end, sink, *wall_batches[tid]);
      mesh_contacts(begin, end, sink, *wall_batches[tid], touches, memory);
      contacts_done[tid].pass.store(pass, std::memory_order_release);
      n_contacts += sink.contacts;
      worst = std::max(worst, sink.worst);
      // Per body, in a fixed order over threads: gravity + Σ element forces, and the
      // element torques plus arm × force about the centre of mass.
      // Plain spheres: element k is the body, no arm (the kick in blocks of the sphere
      // integrator's chunk size, while the block's forces are in the L1 cache).
      auto sum_spheres = [&](int lo, int hi) {
        for (int c0 = lo; c0 < hi; c0 += kSphereChunk) {
          const int c1 = std::min(hi, c0 + kSphereChunk);
          for (int ib = c0, k = body_first[c0]; ib < c1; ++ib, ++k) {
            b.force[ib] = b.mass[ib] * sc.gravity + thread_sum(tf, k);
            b.torque[ib] = thread_sum(tt, k);
          }
          if (kick > 0.0) kinetic += kick_spheres(sphere_run(c0, c1, false), kick, &b.mass[c0]);
        }
      };
      auto sum_general = [&](int ib) {
        Eigen::Vector3d f = b.mass[ib] * sc.gravity, tq = Eigen::Vector3d::Zero();
        for (int k = body_first[ib], last = body_end(ib); k < last; ++k) {
          const Eigen::Vector3d fe = thread_sum(tf, k), te = thread_sum(tt, k);
          f += fe;
          tq += elem_has_arm[k] ? Eigen::Vector3d(te + elem_arm[k].cross(fe)) : te;
        }
        b.force[ib] = f;
        b.torque[ib] = tq;
        if (kick > 0.0) {
          kick_body(ib, kick);
          kinetic += body_kinetic_energy(ib);
        }
      };
      // No barrier: only the threads before this one write to its elements (pairs run
      // from i to j > i), and only below `shared`, the end of their written ranges. So the
      // bodies above it are summed at once, and the rest once those threads have marked
      // their contacts done (a thread that finished its contacts early sums meanwhile).
      const auto [blo, bhi] = body_share(tid, threads);
      int shared = 0;
      for (int th = 0; th < tid; ++th) shared = std::max(shared, part.written_end[th]);
      const int bmid = static_cast<int>(
          std::lower_bound(body_first.begin() + blo, body_first.begin() + bhi, shared) - body_first.begin());
      for_each_body(bmid, bhi, sum_spheres, sum_general);
      for (int th = 0; th < tid; ++th) wait_for_mark(contacts_done[th].pass, pass);
      for_each_body(blo, bmid, sum_spheres, sum_general);
    }
    contacts = n_contacts;
    if (kick > 0.0) kinetic_now = kinetic;
    if (worst > sc.max_overlap)
      throw Error(fmt::format("dem: blow-up at t = {:.6g} s: an overlap reached {:.0f} % of a sphere radius "
                              "(limit {:.0f} %); the time step {:.3g} s is probably too large for the stiffness, "
                              "or particles were inserted overlapping",
                              t, 100 * worst, 100 * sc.max_overlap, dt));
  }

  // ---- integration -------------------------------------------------------------------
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

  /// First half kick and drift in one pass over the bodies (x, q and element positions at
  /// t + dt, then the element records for the force loop). Throws if a body's state is no
  /// longer finite.
  void kick_and_drift() {
    if (derived_stale) refresh_body_constants();
    bodies_changed = false;
    long bad = -1;
    double disp2 = 0.0;
    const bool track = nl.ref_x.size() == e.size();
    const bool parallel = e.size() > kParallelMin;  // as in compute_forces: the same teams
#pragma omp parallel reduction(max : bad, disp2) if (parallel)
    {
      // Runs of plain spheres: the vectorised integrator; clumps (and any other body): the
      // midpoint rule for the orientation, Euler's equations through ω = R I⁻¹ Rᵀ L.
      const int tid = omp_get_thread_num(), nth = omp_get_num_threads();
      const auto [blo, bhi] = drift_share(tid, nth);
      for_each_body(
          blo, bhi,
          [&](int lo, int hi) {
            const DriftResult r = kick_drift_spheres(sphere_run(lo, hi, track), dt);
            disp2 = std::max(disp2, r.max_disp2);
            if (r.first_bad >= 0) bad = std::max(bad, static_cast<long>(lo + r.first_bad));
          },
          [&](int i) {
            kick_body(i, 0.5 * dt);
            b.x[i] += b.v[i] * dt;
            if (!b.x[i].allFinite() || !b.v[i].allFinite()) bad = std::max(bad, static_cast<long>(i));
            const int first = body_first[i];
            // Midpoint rule: orientation at t + dt/2 gives ω for the full rotation.
            const Eigen::Quaterniond q_half = (rotation_quaternion(b.omega[i] * (0.5 * dt)) * b.q[i]).normalized();
            const Eigen::Vector3d w_half = omega_of(i, q_half);
            b.q[i] = (rotation_quaternion(w_half * dt) * b.q[i]).normalized();
            const Eigen::Matrix3d R = b.q[i].toRotationMatrix();  // once for ω, the elements and the records
            b.omega[i] = omega_of(i, R, b.L[i]);
            const auto& s = sc.shapes[b.shape[i]];
            for (int k = 0; k < static_cast<int>(s.spheres.size()); ++k) e.x[first + k] = b.x[i] + R * s.spheres[k].centre;
            if (track)
              for (int k = first, last = body_end(i); k < last; ++k) disp2 = std::max(disp2, (e.x[k] - nl.ref_x[k]).squaredNorm());
            refresh_records(i, &R);
          });
    }
    max_disp2 = track ? disp2 : HUGE_VAL;
    if (bad >= 0)
      throw Error(fmt::format("dem: blow-up at t = {:.6g} s: body {} has a non-finite position or velocity; "
                              "the time step {:.3g} s is probably too large for the stiffness",
                              t + dt, b.id[bad], dt));
  }

  /// Sphere bodies [lo, hi) of one run (their elements are consecutive too).
  SphereRun sphere_run(int lo, int hi, bool track) {
    const int k = body_first[lo];
    SphereRun r;
    r.n = hi - lo;
    r.v = b.v[lo].data(), r.L = b.L[lo].data(), r.x = b.x[lo].data(), r.omega = b.omega[lo].data();
    r.q = b.q[lo].coeffs().data();
    r.force = b.force[lo].data(), r.torque = b.torque[lo].data();
    r.inv_mass = &inv_mass[lo], r.inertia = b.inertia[lo].data(), r.inv_inertia = inv_inertia[lo].data();
    r.ex = e.x[k].data(), r.ref_x = track ? nl.ref_x[k].data() : nullptr, r.radius = &e.r[k];
    r.xr = &xr[k], r.kin = &kin[k];
    return r;
  }

  void remove_escaped() {
    if (!sc.domain) return;
    std::vector<char> gone(b.size(), 0);
    long n = 0;
    for (std::size_t i = 0; i < b.size(); ++i)
      if (!sc.domain->contains(b.x[i])) gone[i] = 1, ++n;
    if (n == 0) return;
    stats.lost += n;
    remove_bodies(gone);
  }

  // ---- factories ---------------------------------------------------------------------
  static Eigen::Quaterniond random_orientation(std::mt19937_64& g) {
    std::normal_distribution<double> nd(0.0, 1.0);
    Eigen::Quaterniond q(nd(g), nd(g), nd(g), nd(g));
    return q.normalized();
  }

  void run_factories() {
    const long attempt_every = std::max(1L, static_cast<long>(std::lround(2e-3 / dt)));
    for (std::size_t f = 0; f < sc.factories.size(); ++f) {
      const Factory& fd = sc.factories[f];
      FactoryState& st = factories[f];
      if (t < fd.start || step_index < st.next_attempt_step) continue;
      const Shape& shape = sc.shapes[fd.shape];
      const double body_mass = sc.materials.material(fd.material).density * shape.volume;
      long want;
      if (fd.count_mode()) {
        want = fd.count - st.inserted;
      } else {
        const double target = std::min(fd.total_mass, fd.mass_rate * (t - fd.start + attempt_every * dt));
        want = static_cast<long>(std::floor((target - st.mass) / body_mass + 1e-9));
        if (st.mass + body_mass > fd.total_mass * (1 + 1e-9)) want = 0;
      }
      if (want <= 0) continue;
      st.next_attempt_step = step_index + attempt_every;
      const double R = shape.bounding_radius();
      Eigen::Vector3d lo = fd.region_min + Eigen::Vector3d::Constant(R), hi = fd.region_max - Eigen::Vector3d::Constant(R);
      for (int d = 0; d < 3; ++d)
        if (lo[d] > hi[d]) lo[d] = hi[d] = 0.5 * (fd.region_min[d] + fd.region_max[d]);
      // Elements already near the region.
      std::vector<std::pair<Eigen::Vector3d, double>> near;
      double rmax_all = 0.0;
      for (const auto& s : sc.shapes) rmax_all = std::max(rmax_all, s.max_radius());
      const Eigen::Vector3d pad = Eigen::Vector3d::Constant(R + rmax_all);
      const Eigen::AlignedBox3d zone(fd.region_min - pad, fd.region_max + pad);
      for (std::size_t k = 0; k < e.size(); ++k)
        if (zone.contains(e.x[k])) near.emplace_back(e.x[k], e.r[k]);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      const long tries = 20 * want + 100;
      long placed = 0;
      for (long attempt = 0; attempt < tries && placed < want; ++attempt) {
        const Eigen::Vector3d c(lo.x() + u(rng) * (hi.x() - lo.x()), lo.y() + u(rng) * (hi.y() - lo.y()),
                                lo.z() + u(rng) * (hi.z() - lo.z()));
        const Eigen::Quaterniond q = random_orientation(rng);
        const Eigen::Matrix3d Rm = q.toRotationMatrix();
        bool free = true;
        for (const auto& s : shape.spheres) {
          const Eigen::Vector3d xs = c + Rm * s.centre;
          for (const auto& [xn, rn] : near)
            if ((xs - xn).squaredNorm() < (s.radius + rn) * (s.radius + rn)) {
              free = false;
              break;
            }
          if (!free) break;
        }
        if (!free) continue;
        Particle p;
        p.shape = fd.shape;
        p.material = fd.material;
        p.position = c;
        p.velocity = fd.velocity;
        p.orientation = q;
        append_body(p);
        for (const auto& s : shape.spheres) near.emplace_back(c + Rm * s.centre, s.radius);
        ++placed;
        ++st.inserted;
        st.mass += body_mass;
        ++stats.inserted;
      }
    }
  }

  // ---- the step ----------------------------------------------------------------------
  // Energy-surge check, every step: kinetic energy may not grow by more than kSurgeFactor
  // over its value kSurgeWindow steps earlier, unless it stays below the run's natural
  // scale M (|g| 10 r_max + v²) (v: the largest prescribed body or wall speed).
  static constexpr int kSurgeWindow = 16;
  static constexpr double kSurgeFactor = 1e3;
  std::array<double, kSurgeWindow> kinetic_history{};
  double kinetic_now = 0.0;  // summed by the final half kick

  double energy_scale() const {
    double m = 0.0, v2 = 0.0, rmax = 0.0;
    for (double x : b.mass) m += x;
    for (const auto& sh : sc.shapes) rmax = std::max(rmax, sh.max_radius());
    for (const auto& p : sc.particles) v2 = std::max(v2, p.velocity.squaredNorm());
    for (const auto& f : sc.factories) v2 = std::max(v2, f.velocity.squaredNorm());
    for (const auto& w : sc.walls) {
      const double vw = w.motion.kind == Motion::Kind::translate ? w.motion.velocity.norm()
                                                                 : 2 * std::numbers::pi * w.motion.frequency * w.motion.amplitude;
      v2 = std::max(v2, vw * vw);
    }
    return m * (sc.gravity.norm() * 10.0 * rmax + v2);
  }

  void check_energy_surge() {
    double& oldest = kinetic_history[step_index % kSurgeWindow];
    if (kinetic_now > kSurgeFactor * oldest && kinetic_now > kSurgeFactor * energy_scale())
      throw Error(fmt::format("dem: blow-up at t = {:.6g} s: kinetic energy jumped from {:.3g} J to {:.3g} J within {} "
                              "steps; the time step {:.3g} s is probably too large for the stiffness",
                              t, oldest, kinetic_now, kSurgeWindow, dt));
    oldest = kinetic_now;
  }

  /// Translational + rotational kinetic energy of body i [J].
  double body_kinetic_energy(std::size_t i) const {
    return 0.5 * b.mass[i] * b.v[i].squaredNorm() + 0.5 * b.omega[i].dot(b.L[i]);
  }

  void step() {
    kick_and_drift();
    t += dt;
    ++step_index;
    remove_escaped();
    run_factories();
    if (needs_rebuild()) rebuild();
    // Bodies inserted or removed this step invalidate the velocities predicted in the drift.
    compute_forces(/*predicted=*/!bodies_changed, /*kick=*/0.5 * dt);  // and the final half kick
    ++stats.steps;
    check_energy_surge();
  }
};

// ---- Simulation ----------------------------------------------------------------------
Simulation::Simulation(Scenario scenario) : impl_(std::make_unique<Impl>()) {
  impl_->sc = std::move(scenario);
  impl_->setup();
}
Simulation::~Simulation() = default;

void Simulation::step() {
  const auto t0 = std::chrono::steady_clock::now();
  impl_->step();
  impl_->stats.wall_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Simulation::run_until(double t_end, const std::function<void()>& after_step) {
  while (impl_->t < t_end - 0.5 * impl_->dt) {
    step();
    if (after_step) after_step();
  }
}

double Simulation::time() const { return impl_->t; }
double Simulation::dt() const { return impl_->dt; }
const Scenario& Simulation::scenario() const { return impl_->sc; }
const BodyState& Simulation::bodies() const { return impl_->b; }
const ElementState& Simulation::elements() const { return impl_->e; }
const RunStats& Simulation::stats() const { return impl_->stats; }
std::size_t Simulation::contact_count() const { return impl_->contacts; }
std::size_t Simulation::neighbour_pairs() const { return impl_->nl.pairs(); }

bool Simulation::factories_done() const {
  const auto& sc = impl_->sc;
  for (std::size_t f = 0; f < sc.factories.size(); ++f) {
    const Factory& fd = sc.factories[f];
    const auto& st = impl_->factories[f];
    if (fd.count_mode()) {
      if (st.inserted < fd.count) return false;
    } else {
      const double body_mass = sc.materials.material(fd.material).density * sc.shapes[fd.shape].volume;
      if (st.mass + body_mass <= fd.total_mass * (1 + 1e-9)) return false;
    }
  }
  return true;
}

double Simulation::factory_mass(int f) const { return impl_->factories.at(f).mass; }
Eigen::Vector3d Simulation::wall_displacement(int w) const { return impl_->sc.walls[w].motion.displacement(impl_->t); }

int Simulation::add_particle(const Particle& p) {
  const int i = impl_->append_body(p);
  impl_->rebuild();
  impl_->compute_forces();
  return i;
}

double Simulation::kinetic_energy() const {
  const auto& b = impl_->b;
  double k = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) k += impl_->body_kinetic_energy(i);
  return k;
}

Eigen::Vector3d Simulation::angular_momentum() const {
  const auto& b = impl_->b;
  Eigen::Vector3d L = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < b.size(); ++i) L += b.L[i] + b.mass[i] * b.x[i].cross(b.v[i]);
  return L;
}

// ---- checkpoint ----------------------------------------------------------------------
namespace {

constexpr char kMagic[8] = {'P', 'B', 'D', 'E', 'M', 'C', 'K', '4'};

/// Binary archive writer/reader with one interface, so save and load list the state once.
struct OutArchive {
  std::ostream& os;
  template <class T>
  void scalar(const T& v) {
    os.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    scalar<std::uint64_t>(v.size());
    if (!v.empty()) os.write(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
  template <class T>
  void nested(const std::vector<std::vector<T>>& v) {
    scalar<std::uint64_t>(v.size());
    for (const auto& x : v) vec(x);
  }
  void text(const std::string& s) {
    scalar<std::uint64_t>(s.size());
    os.write(s.data(), s.size());
  }
};

struct InArchive {
  std::istream& is;
  void check(std::uint64_t n) {
    if (!is || n > (1ull << 34)) throw Error("dem: checkpoint is truncated or corrupt");
  }
  template <class T>
  void scalar(T& v) {
    is.read(reinterpret_cast<char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    scalar(n);
    check(n);
    v.resize(n);
    if (n) is.read(reinterpret_cast<char*>(v.data()), sizeof(T) * n);
  }
  template <class T>
  void nested(std::vector<std::vector<T>>& v) {
    std::uint64_t n = 0;
    scalar(n);
    check(n);
    v.resize(n);
    for (auto& x : v) vec(x);
  }
  void text(std::string& s) {
    std::uint64_t n = 0;
    scalar(n);
    check(n);
    s.resize(n);
    is.read(s.data(), n);
  }
};

/// Every piece of state a bit-for-bit resume needs, in one list for both directions.
template <class Archive, class State>
void archive_state(Archive& ar, State& m, std::string& rng_text) {
  ar.scalar(m.t);
  ar.scalar(m.step_index);
  ar.scalar(m.stats);
  ar.scalar(m.next_id);
  ar.scalar(m.rebuild_needed);
  auto& b = m.b;
  ar.vec(b.id), ar.vec(b.shape), ar.vec(b.material), ar.vec(b.x), ar.vec(b.v), ar.vec(b.omega);
  ar.vec(b.L), ar.vec(b.q), ar.vec(b.mass), ar.vec(b.inertia), ar.vec(b.force), ar.vec(b.torque);
  ar.vec(m.e.body), ar.vec(m.e.x), ar.vec(m.e.r), ar.vec(m.e_local), ar.vec(m.body_first);
  ar.vec(m.nl.offset), ar.vec(m.nl.j), ar.vec(m.nl.history), ar.vec(m.nl.active), ar.vec(m.nl.ref_x);
  ar.vec(m.plane_history);
  ar.vec(m.plane_active);
  ar.nested(m.mesh_candidates);
  ar.nested(m.mesh_memory);
  ar.vec(m.mesh_ref_disp);
  ar.vec(m.plane_cand_offset), ar.vec(m.plane_cand), ar.vec(m.plane_ref_disp);
  ar.vec(m.factories);
  ar.text(rng_text);
  ar.scalar(m.contacts);
}

}  // namespace

void Simulation::save_checkpoint(const std::filesystem::path& path) const {
  const Impl& m = *impl_;
  std::ostringstream rng;
  rng << m.rng;
  std::string rng_text = rng.str();
  write_file_atomic(path, [&](std::ostream& os) {
    os.write(kMagic, 8);
    OutArchive ar{os};
    archive_state(ar, m, rng_text);
  });
}

void Simulation::load_checkpoint(const std::filesystem::path& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw Error(fmt::format("dem: cannot read checkpoint '{}'", path.string()));
  char magic[8];
  is.read(magic, 8);
  if (!is || std::memcmp(magic, kMagic, 8) != 0)
    throw Error(fmt::format("dem: '{}' is not a powderbench checkpoint (or from another version)", path.string()));
  Impl& m = *impl_;
  InArchive ar{is};
  std::string rng_text;
  archive_state(ar, m, rng_text);
  if (!is) throw Error(fmt::format("dem: checkpoint '{}' is truncated", path.string()));
  std::istringstream rng(rng_text);
  rng >> m.rng;
  const std::size_t n = m.e.size();
  bool ok = m.mesh_candidates.size() == n && m.mesh_memory.size() == n && m.plane_history.size() == n * m.planes.size() &&
            m.nl.offset.size() == n + 1 && m.mesh_ref_disp.size() == m.meshes.size() &&
            m.plane_cand_offset.size() == n + 1 && m.plane_ref_disp.size() == m.planes.size() &&
            m.factories.size() == m.sc.factories.size();
  for (const auto s : m.b.shape) ok = ok && s >= 0 && s < static_cast<int>(m.sc.shapes.size());
  if (!ok) throw Error(fmt::format("dem: checkpoint '{}' does not match this scenario", path.string()));
  m.pending_new_to_old.clear();
  m.list_wall_elements();
  m.part = {};
  m.derived_stale = true;
}

}  // namespace pb::dem
