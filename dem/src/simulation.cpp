// The DEM engine: velocity-Verlet (kick–drift–kick) translation, angular momentum with a
// midpoint quaternion update for rigid clumps, Hertz–Mindlin/JKR contacts between element
// spheres, plane and triangle-mesh walls, factories, domain removal and checkpoints.
#include "pb/dem/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "mesh_wall.hpp"
#include "neighbour_list.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/dem/contact_law.hpp"

namespace pb::dem {
namespace {

/// exp map: rotation by the vector θ = ω dt, as a unit quaternion.
Eigen::Quaterniond rotation_quaternion(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  if (angle < 1e-300) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, theta / angle));
}

/// Analytic wall: a plane (radius 0; normal towards the particles) or the inside of an
/// infinite cylinder (point on the axis, normal = axis direction, radius > 0).
struct PlaneWall {
  int wall;
  Eigen::Vector3d point, normal;
  double radius = 0.0;
};

struct MeshWall {
  int wall;
  TriangleGrid grid;
};

struct MeshContactMemory {
  long key;  ///< (mesh wall index << 32) | triangle
  ContactHistory history;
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
  bool rebuild_needed = true;
  bool bodies_changed = false;  // bodies added/removed since the last drift
  std::vector<int> pending_new_to_old;

  std::vector<FactoryState> factories;
  std::mt19937_64 rng;
  std::vector<char> shape_is_sphere;  // one element at the centroid: isotropic inertia, no lever arms

  std::vector<std::vector<Eigen::Vector3d>> tf, tt;  // per-thread force/torque buffers
  std::size_t contacts = 0;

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
        planes.push_back({w, wall.point, wall.normal.normalized()});
      } else if (wall.kind == Wall::Kind::cylinder) {
        planes.push_back({w, wall.point, wall.normal.normalized(), wall.radius});
      } else if (wall.kind == Wall::Kind::box) {
        for (int d = 0; d < 3; ++d) {
          Eigen::Vector3d n = Eigen::Vector3d::Zero();
          n[d] = 1.0;
          planes.push_back({w, wall.min, n});
          planes.push_back({w, wall.max, -n});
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
    ++stats.neighbour_builds;
    rebuild_needed = false;
  }

  bool needs_rebuild() const {
    if (rebuild_needed) return true;
    if (nl.max_displacement(e.x) > 0.5 * skin) return true;
    for (std::size_t m = 0; m < meshes.size(); ++m)
      if ((sc.walls[meshes[m].wall].motion.displacement(t) - mesh_ref_disp[m]).norm() > 0.5 * skin) return true;
    return false;
  }

  // ---- forces ------------------------------------------------------------------------
  // Velocities at the force evaluation time t+dt, predicted from the half-step values with
  // the previous forces (second-order accurate damping; plain half-step velocities bias
  // strongly damped impacts by several per cent).
  std::vector<Eigen::Vector3d> v_eval, w_eval;

  void predict_velocity(int i) {
    v_eval[i] = b.v[i] + b.force[i] * (0.5 * dt / b.mass[i]);
    w_eval[i] = omega_of(i, b.q[i], b.L[i] + 0.5 * dt * b.torque[i]);
  }

  void predict_velocities() {
    v_eval.resize(b.size());
    w_eval.resize(b.size());
#pragma omp parallel for schedule(static) if (b.size() > kParallelMin)
    for (int i = 0; i < static_cast<int>(b.size()); ++i) predict_velocity(i);
  }

  Eigen::Vector3d point_velocity(int body, const Eigen::Vector3d& p) const {
    return v_eval[body] + w_eval[body].cross(p - b.x[body]);
  }

  /// Rolling-friction torque on `body` (EDEM constant directional model), capped so that it
  /// cannot reverse the spin within one step (a constant torque would otherwise make
  /// resting particles chatter). Compares squares: one square root (|ω|) per call.
  Eigen::Vector3d rolling(int body, double mu_r, double fn, double lever) const {
    return rolling_torque(mu_r, fn, lever, w_eval[body], b.L[body].squaredNorm() / (dt * dt));
  }

  /// Distance from a body's centre to a contact point on its element sphere of radius r at
  /// overlap δ: exact without a square root when the body is a plain sphere.
  double lever(int body, const Eigen::Vector3d& xc, double r, double delta) const {
    return shape_is_sphere[b.shape[body]] ? r - 0.5 * delta : (xc - b.x[body]).norm();
  }

  /// Applies one contact on element i (body bi) at point xc; other body bj (−1: wall).
  void apply(int tid, int bi, int bj, const Eigen::Vector3d& xc, const ContactResult& c, const PairLaw& law,
             double lever_i, double lever_j) {
    auto& F = tf[tid];
    auto& T = tt[tid];
    F[bi] += c.force;
    T[bi] += (xc - b.x[bi]).cross(c.force);
    if (law.mu_r > 0.0) T[bi] += rolling(bi, law.mu_r, c.fn_magnitude, lever_i);
    if (bj >= 0) {
      F[bj] -= c.force;
      T[bj] -= (xc - b.x[bj]).cross(c.force);
      if (law.mu_r > 0.0) T[bj] += rolling(bj, law.mu_r, c.fn_magnitude, lever_j);
    }
  }

  // This step's wall positions and velocities, computed once per step, not per element.
  std::vector<Eigen::Vector3d> plane_origin, plane_velocity, mesh_disp, mesh_velocity;

  /// `predicted`: v_eval/w_eval are already set (by kick_and_drift).
  void compute_forces(bool predicted = false) {
    if (!predicted) predict_velocities();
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
    const int threads = e.size() > kParallelMin ? omp_get_max_threads() : 1;
    tf.resize(threads);
    tt.resize(threads);
    const std::size_t nb = b.size();
    std::size_t n_contacts = 0;
    double worst = 0.0;
#pragma omp parallel reduction(+ : n_contacts) reduction(max : worst) if (e.size() > kParallelMin)
    {
      const int tid = omp_get_thread_num();
      tf[tid].assign(nb, Eigen::Vector3d::Zero());
      tt[tid].assign(nb, Eigen::Vector3d::Zero());
      std::vector<MeshTouch> touches;
      std::vector<MeshContactMemory> memory;
#pragma omp for schedule(static)
      for (int i = 0; i < static_cast<int>(e.size()); ++i) {
        const int bi = e.body[i];
        const int mi = b.material[bi];
        // element–element
        for (int k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
          const int j = nl.j[k];
          const int bj = e.body[j];
          const PairLaw& law = sc.materials.law(mi, b.material[bj]);
          const Eigen::Vector3d d = e.x[i] - e.x[j];
          const double reach_ij = e.r[i] + e.r[j];
          const double d2 = d.squaredNorm();
          if (d2 >= reach_ij * reach_ij) {  // most listed pairs: apart, no square root
            if (!nl.active[k]) continue;    // and no history to touch
            ContactHistory& h = nl.history[k];
            if (!h.bonded) {
              h = ContactHistory{};
              nl.active[k] = 0;
              continue;
            }
          }
          ContactHistory& h = nl.history[k];
          const double dist = std::sqrt(d2);
          const double delta = reach_ij - dist;
          ContactKinematics kin;
          kin.n = d / dist;
          kin.delta = delta;
          kin.R_eff = e.r[i] * e.r[j] / (e.r[i] + e.r[j]);
          kin.m_eff = b.mass[bi] * b.mass[bj] / (b.mass[bi] + b.mass[bj]);
          const Eigen::Vector3d xc = e.x[i] - (e.r[i] - 0.5 * delta) * kin.n;
          kin.v_rel = point_velocity(bi, xc) - point_velocity(bj, xc);
          const ContactResult c = evaluate_contact(law, kin, dt, h);
          nl.active[k] = c.active || h.bonded;
          if (!c.active) continue;
          ++n_contacts;
          worst = std::max(worst, delta / std::min(e.r[i], e.r[j]));
          apply(tid, bi, bj, xc, c, law, lever(bi, xc, e.r[i], delta), lever(bj, xc, e.r[j], delta));
        }
        // element–plane
        for (std::size_t p = 0; p < planes.size(); ++p) {
          const auto& pw = planes[p];
          const Eigen::Vector3d rel = e.x[i] - plane_origin[p];
          Eigen::Vector3d normal = pw.normal;
          double dist = rel.dot(pw.normal);
          if (pw.radius > 0.0) {  // inside a cylinder: distance to the mantle, normal inwards
            const Eigen::Vector3d radial = rel - dist * pw.normal;
            const double rho = radial.norm();
            dist = pw.radius - rho;
            normal = rho > 0.0 ? Eigen::Vector3d(-radial / rho) : Eigen::Vector3d::UnitX();
          }
          const double delta = e.r[i] - dist;
          const std::size_t slot = i * planes.size() + p;
          if (delta <= 0.0) {  // apart: touch the history only if it is in use
            if (!plane_active[slot]) continue;
            if (!plane_history[slot].bonded) {
              plane_history[slot] = ContactHistory{};
              plane_active[slot] = 0;
              continue;
            }
          }
          ContactHistory& h = plane_history[slot];
          const PairLaw& law = sc.materials.law(mi, sc.walls[pw.wall].material);
          ContactKinematics kin{normal, delta, e.r[i], b.mass[bi], Eigen::Vector3d::Zero()};
          const Eigen::Vector3d xc = e.x[i] - (e.r[i] - 0.5 * delta) * kin.n;
          kin.v_rel = point_velocity(bi, xc) - plane_velocity[p];
          const ContactResult c = evaluate_contact(law, kin, dt, h);
          plane_active[slot] = c.active || h.bonded;
          if (!c.active) continue;
          ++n_contacts;
          worst = std::max(worst, delta / e.r[i]);
          apply(tid, bi, -1, xc, c, law, lever(bi, xc, e.r[i], delta), 0.0);
        }
        // element–mesh
        if (!mesh_candidates[i].empty() || !mesh_memory[i].empty()) {
          memory.clear();
          for (std::size_t m = 0; m < meshes.size(); ++m) {
            const Wall& wall = sc.walls[meshes[m].wall];
            const Eigen::Vector3d p = e.x[i] - mesh_disp[m];
            touches.clear();
            for (int key : mesh_candidates[i]) {
              if (static_cast<std::size_t>(key >> 24) != m) continue;
              const int f = key & 0xFFFFFF;
              const ClosestPoint cp = closest_point_on_triangle(wall.mesh, f, p);
              const double dist = (p - cp.point).norm();
              if (dist < e.r[i] + reach && dist > 0.0) touches.push_back({f, cp, dist});
            }
            resolve_mesh_touches(wall.mesh, p, touches);
            const PairLaw& law = sc.materials.law(mi, wall.material);
            for (const auto& tch : touches) {
              const long key = (static_cast<long>(m) << 32) | tch.triangle;
              ContactHistory h;
              for (const auto& old : mesh_memory[i])
                if (old.key == key) h = old.history;
              const double delta = e.r[i] - tch.distance;
              if (delta <= 0.0 && !h.bonded) continue;
              ContactKinematics kin;
              kin.n = (p - tch.cp.point) / tch.distance;
              kin.delta = delta;
              kin.R_eff = e.r[i];
              kin.m_eff = b.mass[bi];
              const Eigen::Vector3d xc = e.x[i] - (e.r[i] - 0.5 * delta) * kin.n;
              kin.v_rel = point_velocity(bi, xc) - mesh_velocity[m];
              const ContactResult c = evaluate_contact(law, kin, dt, h);
              if (!c.active) continue;
              memory.push_back({key, h});
              ++n_contacts;
              worst = std::max(worst, delta / e.r[i]);
              apply(tid, bi, -1, xc, c, law, lever(bi, xc, e.r[i], delta), 0.0);
            }
          }
          mesh_memory[i] = memory;
        }
      }
    }
    contacts = n_contacts;
    // Fixed-order reduction over threads, plus gravity.
    for (std::size_t i = 0; i < nb; ++i) {
      b.force[i] = b.mass[i] * sc.gravity + tf[0][i];
      b.torque[i] = tt[0][i];
    }
    for (int k = 1; k < threads; ++k) {
      const Eigen::Vector3d* f = tf[k].data();
      const Eigen::Vector3d* q = tt[k].data();
      for (std::size_t i = 0; i < nb; ++i) {
        b.force[i] += f[i];
        b.torque[i] += q[i];
      }
    }
    if (worst > sc.max_overlap)
      throw Error(fmt::format("dem: blow-up at t = {:.6g} s: an overlap reached {:.0f} % of a sphere radius "
                              "(limit {:.0f} %); the time step {:.3g} s is probably too large for the stiffness, "
                              "or particles were inserted overlapping",
                              t, 100 * worst, 100 * sc.max_overlap, dt));
  }

  // ---- integration -------------------------------------------------------------------
  /// World angular velocity from angular momentum: ω = R I⁻¹ Rᵀ L.
  Eigen::Vector3d omega_of(int i, const Eigen::Quaterniond& q, const Eigen::Vector3d& L) const {
    if (shape_is_sphere[b.shape[i]]) return L / b.inertia[i].x();
    const Eigen::Matrix3d R = q.toRotationMatrix();
    return R * (R.transpose() * L).cwiseQuotient(b.inertia[i]);
  }
  Eigen::Vector3d omega_of(int i, const Eigen::Quaterniond& q) const { return omega_of(i, q, b.L[i]); }

  /// Half kick: v += F h/m, L += τ h, ω from L.
  void kick_body(int i, double h) {
    b.v[i] += b.force[i] * (h / b.mass[i]);
    b.L[i] += b.torque[i] * h;
    b.omega[i] = omega_of(i, b.q[i]);
  }

  /// First half kick and drift in one pass over the bodies (x, q and element positions at
  /// t + dt). Throws if a body's state is no longer finite.
  void kick_and_drift() {
    bodies_changed = false;
    long bad = -1;
    v_eval.resize(b.size());
    w_eval.resize(b.size());
#pragma omp parallel for schedule(static) if (b.size() > kParallelMin) reduction(max : bad)
    for (int i = 0; i < static_cast<int>(b.size()); ++i) {
      kick_body(i, 0.5 * dt);
      b.x[i] += b.v[i] * dt;
      if (!b.x[i].allFinite() || !b.v[i].allFinite()) bad = std::max(bad, static_cast<long>(i));
      if (shape_is_sphere[b.shape[i]]) {
        // ω is constant over the step for isotropic inertia; q̇ = ½ (0, ω) q to first order
        // (a sphere's orientation only labels it, and this needs no trigonometry).
        const Eigen::Quaterniond w(0.0, 0.5 * dt * b.omega[i].x(), 0.5 * dt * b.omega[i].y(), 0.5 * dt * b.omega[i].z());
        b.q[i].coeffs() += (w * b.q[i]).coeffs();
        b.q[i].normalize();
        e.x[body_first[i]] = b.x[i];
        predict_velocity(i);
        continue;
      }
      // Midpoint rule: orientation at t + dt/2 gives ω for the full rotation.
      const Eigen::Quaterniond q_half = (rotation_quaternion(b.omega[i] * (0.5 * dt)) * b.q[i]).normalized();
      const Eigen::Vector3d w_half = omega_of(i, q_half);
      b.q[i] = (rotation_quaternion(w_half * dt) * b.q[i]).normalized();
      b.omega[i] = omega_of(i, b.q[i]);
      const Eigen::Matrix3d R = b.q[i].toRotationMatrix();
      const auto& s = sc.shapes[b.shape[i]];
      for (int k = 0; k < static_cast<int>(s.spheres.size()); ++k)
        e.x[body_first[i] + k] = b.x[i] + R * s.spheres[k].centre;
      predict_velocity(i);
    }
    if (bad >= 0)
      throw Error(fmt::format("dem: blow-up at t = {:.6g} s: body {} has a non-finite position or velocity; "
                              "the time step {:.3g} s is probably too large for the stiffness",
                              t + dt, b.id[bad], dt));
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

  /// Final half kick, summing the kinetic energy on the way.
  void kick_and_measure(double h) {
    double k = 0.0;
#pragma omp parallel for schedule(static) if (b.size() > kParallelMin) reduction(+ : k)
    for (int i = 0; i < static_cast<int>(b.size()); ++i) {
      kick_body(i, h);
      k += body_kinetic_energy(i);
    }
    kinetic_now = k;
  }

  void step() {
    kick_and_drift();
    t += dt;
    ++step_index;
    remove_escaped();
    run_factories();
    if (needs_rebuild()) rebuild();
    // Bodies inserted or removed this step invalidate the velocities predicted in the drift.
    compute_forces(/*predicted=*/!bodies_changed);
    kick_and_measure(0.5 * dt);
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

constexpr char kMagic[8] = {'P', 'B', 'D', 'E', 'M', 'C', 'K', '3'};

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
            m.factories.size() == m.sc.factories.size();
  for (const auto s : m.b.shape) ok = ok && s >= 0 && s < static_cast<int>(m.sc.shapes.size());
  if (!ok) throw Error(fmt::format("dem: checkpoint '{}' does not match this scenario", path.string()));
  m.pending_new_to_old.clear();
}

}  // namespace pb::dem
