// Velocity-Verlet (kick–drift–kick) translation and angular momentum with a midpoint
// quaternion update for clumps; the per-step element records the contact loop reads.
//
// Velocities at the force evaluation time t+dt are predicted from the half-step values with
// the previous forces (second-order accurate damping; plain half-step velocities bias
// strongly damped impacts by several per cent).
#include <fmt/format.h>
#include <omp.h>

#include <cmath>

#include "engine_state.hpp"
#include "pb/core/error.hpp"
#include "rotation.hpp"

namespace pb::dem {

void Simulation::Impl::refresh_body_constants() {
  inv_mass.resize(b.size());
  inv_inertia.resize(b.size());
  sphere_inertia.resize(b.size());
  sphere_inv_inertia.resize(b.size());
  impulse_bodies.clear();
  has_impulse.assign(b.size(), 0);
  sphere_runs.clear();
  general_bodies.clear();
  single_material = b.size() ? b.material[0] : -1;
  for (int m : b.material)
    if (m != single_material) single_material = -1;
  for (int i = 0; i < static_cast<int>(b.size()); ++i) {
    inv_mass[i] = 1.0 / b.mass[i];
    inv_inertia[i] = b.inertia[i].cwiseInverse();
    sphere_inertia[i] = b.inertia[i].x(), sphere_inv_inertia[i] = inv_inertia[i].x();
    if (!b.impulse[i].isZero(0.0) || !b.shift[i].isZero(0.0)) impulse_bodies.push_back(i), has_impulse[i] = 1;
    if (!shape_is_sphere[b.shape[i]]) general_bodies.push_back(i);
    else if (!sphere_runs.empty() && sphere_runs.back()[1] == i) ++sphere_runs.back()[1];
    else sphere_runs.push_back({i, i + 1});
  }
  xr.resize(e.size());
  kin.resize(e.size());
  spin_inv.resize(e.size());
  elem_material.resize(e.size());
  elem_arm.assign(e.size(), Eigen::Vector3d::Zero());
  elem_has_arm.resize(e.size());
  for (int k = 0; k < static_cast<int>(e.size()); ++k) {
    elem_material[k] = b.material[e.body[k]];
    elem_has_arm[k] = !shape_is_sphere[b.shape[e.body[k]]];
  }
  // A sphere's constant record fields, once (the sphere integrator writes only what changes).
  for (const auto& [first, last] : sphere_runs)
    for (int i = first; i < last; ++i) kin[body_first[i]].m = b.mass[i], xr[body_first[i]].r = e.r[body_first[i]];
  derived_stale = false;
}

/// Predicted velocities of body i and the records of its elements (positions current).
void Simulation::Impl::refresh_records(int i, const Eigen::Matrix3d* R) {  // R: b.q[i]'s matrix, if at hand
  const Eigen::Vector3d v = b.v[i] + b.force[i] * (0.5 * dt * inv_mass[i]);
  const Eigen::Vector3d L = b.L[i] + 0.5 * dt * b.torque[i];
  const bool sphere = shape_is_sphere[b.shape[i]];
  const Eigen::Vector3d w = R ? omega_of(i, *R, L) : omega_of(i, b.q[i], L);
  // |L| at the force time over dt (for a sphere I|ω|, as the sphere integrator computes it)
  const double cap = (sphere ? w.norm() * b.inertia[i].x() : L.norm()) / dt;
  const double w_inv = inverse_spin_rate(w.x() * w.x() + w.y() * w.y() + w.z() * w.z());  // as the sphere integrator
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
    spin_inv[k] = w_inv;
  }
}

void Simulation::Impl::refresh_all_records() {
  if (derived_stale) refresh_body_constants();
  const int team = e.size() > kParallelMin ? team_size(omp_get_max_threads()) : 1;
#pragma omp parallel for schedule(static) num_threads(team) if (team > 1)
  for (int i = 0; i < static_cast<int>(b.size()); ++i) refresh_records(i);
}

/// First half kick and drift of bodies [blo, bhi) (x, q and element positions at t + dt,
/// then their elements' records for the force loop); the largest squared element
/// displacement since the build into disp2 (with `track`), the last body whose state is no
/// longer finite into bad.
void Simulation::Impl::drift_bodies(int blo, int bhi, bool track, double& disp2, long& bad) {
  // Runs of plain spheres: the vectorised integrator; clumps (and any other body): the
  // midpoint rule for the orientation, Euler's equations through ω = R I⁻¹ Rᵀ L. Which
  // thread drifts a body does not change its result.
  // The sub-stepped contacts' whole step first (v += J/m, x += S/m: the drift then moves
  // them on from there).
  for (int i : impulse_bodies)
    if (blo <= i && i < bhi) b.v[i] += b.impulse[i] * inv_mass[i], b.x[i] += b.shift[i] * inv_mass[i];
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
        for (int k = 0; k < static_cast<int>(s.spheres.size()); ++k)
          e.x[first + k] = b.x[i] + R * (s.spheres[k].centre * b.scale[i]);
        if (track)
          for (int k = first, last = body_end(i); k < last; ++k) disp2 = std::max(disp2, (e.x[k] - nl.ref_x[k]).squaredNorm());
        refresh_records(i, &R);
      });
}

void Simulation::Impl::finish_drift(double disp2, long bad, double at) {
  max_disp2 = nl.ref_x.size() == e.size() ? disp2 : HUGE_VAL;
  if (bad >= 0)
    throw Error(fmt::format("dem: blow-up at t = {:.6g} s: body {} has a non-finite position or velocity; "
                            "the time step {:.3g} s is probably too large for the stiffness",
                            at, b.id[bad], dt));
}

/// First half kick and drift in one pass over the bodies. Throws if a body's state is no
/// longer finite.
void Simulation::Impl::kick_and_drift() {
  if (derived_stale) refresh_body_constants();
  bodies_changed = false;
  long bad = -1;
  double disp2 = 0.0;
  const bool track = nl.ref_x.size() == e.size();
  const bool parallel = e.size() > kParallelMin;  // as in compute_forces: the same shares
  const int threads = parallel ? omp_get_max_threads() : 1, team = parallel ? team_size(threads) : 1;
#pragma omp parallel num_threads(team) reduction(max : bad, disp2) if (parallel)
  for (int tid = omp_get_thread_num(); tid < threads; tid += omp_get_num_threads()) {
    const auto [blo, bhi] = drift_share(tid, threads);
    drift_bodies(blo, bhi, track, disp2, bad);
  }
  finish_drift(disp2, bad, t + dt);
}

/// Sphere bodies [lo, hi) of one run (their elements are consecutive too).
SphereRun Simulation::Impl::sphere_run(int lo, int hi, bool track) {
  const int k = body_first[lo];
  SphereRun r;
  r.n = hi - lo;
  r.v = b.v[lo].data(), r.L = b.L[lo].data(), r.x = b.x[lo].data(), r.omega = b.omega[lo].data();
  r.q = sc.sphere_orientation ? b.q[lo].coeffs().data() : nullptr;
  r.force = b.force[lo].data(), r.torque = b.torque[lo].data();
  r.inv_mass = &inv_mass[lo], r.inertia = &sphere_inertia[lo], r.inv_inertia = &sphere_inv_inertia[lo];
  r.ex = e.x[k].data(), r.ref_x = track ? nl.ref_x[k].data() : nullptr;
  r.xr = &xr[k], r.kin = &kin[k], r.spin_inv = &spin_inv[k];
  return r;
}

}  // namespace pb::dem
