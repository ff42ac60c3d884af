// One force pass: wall motion at this time, the contact loop on every thread, the per-body
// sums in a fixed thread order (no barrier: see below) and the final half kick.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "engine_state.hpp"
#include "pb/core/error.hpp"

namespace pb::dem {

/// The walls' poses and velocities at this time, once per step (not per element).
void Simulation::Impl::update_wall_motion() {
  const std::size_t np = planes.size(), nm = meshes.size();
  plane_origin.resize(np), plane_velocity.resize(np), plane_spin.resize(np), plane_pivot.resize(np);
  for (std::size_t p = 0; p < np; ++p) {
    const Motion& mo = sc.walls[planes[p].wall].motion;
    const Eigen::Vector3d u = mo.displacement(t);
    plane_origin[p] = planes[p].point + u;
    plane_velocity[p] = mo.velocity_at(t);
    plane_spin[p] = mo.angular_velocity(t);
    plane_pivot[p] = mo.spin.pivot + u;
  }
  mesh_disp.resize(nm), mesh_velocity.resize(nm), mesh_spin.resize(nm), mesh_pivot.resize(nm), mesh_rot.resize(nm);
  mesh_turns.resize(nm);
  for (std::size_t m = 0; m < nm; ++m) {
    const Motion& mo = sc.walls[meshes[m].wall].motion;
    mesh_disp[m] = mo.displacement(t);
    mesh_velocity[m] = mo.velocity_at(t);
    mesh_turns[m] = mo.spin.active();
    mesh_spin[m] = mo.angular_velocity(t);
    mesh_pivot[m] = mo.spin.pivot + mesh_disp[m];
    mesh_rot[m] = mo.rotation(t);
  }
}

void Simulation::Impl::gather_impulses(int tid, int blo, int bhi) {
  std::vector<int>& mine = t_impulse_bodies[tid].v;
  mine.clear();
  for (int ib : impulse_bodies)
    if (blo <= ib && ib < bhi) b.impulse[ib].setZero(), b.shift[ib].setZero(), has_impulse[ib] = 0;
  const int elo = blo < static_cast<int>(b.size()) ? body_first[blo] : static_cast<int>(e.size());
  const int ehi = bhi < static_cast<int>(b.size()) ? body_first[bhi] : static_cast<int>(e.size());
  for (int th = 0; th <= tid; ++th)
    for (const ImpulseEntry& en : t_impulses[th].v) {
      if (en.element < elo || en.element >= ehi) continue;  // the bodies' elements are [elo, ehi)
      const int ib = e.body[en.element];  // a plain sphere: its one element
      b.impulse[ib] += en.J;
      b.shift[ib] += en.P;
      if (!has_impulse[ib]) has_impulse[ib] = 1, mine.push_back(ib);
    }
}

/// `predicted`: the element records are already current (kick_and_drift made them, or the
/// drift here will). `kick` > 0: also the final half kick by `kick` of every body, in the
/// same pass as its force sum (the forces are still in cache), with the kinetic energy into
/// kinetic_now and, for plain spheres, the bounds on the next drift.
void Simulation::Impl::compute_forces(bool predicted, double kick, bool drift) {
  if (!predicted || derived_stale) refresh_all_records();
  update_wall_motion();
  // `threads` shares of the contacts, fixed by the configured thread count (their sums'
  // order is the result); `team` threads compute them, each its shares in turn (the result
  // does not depend on it, so the team may shrink while another process holds a core).
  const bool parallel = e.size() > kParallelMin;
  const int threads = parallel ? omp_get_max_threads() : 1;
  const int team = parallel ? team_size(threads) : 1;
  tf.resize(threads);
  tt.resize(threads);
  t_impulses.resize(threads);
  t_impulse_bodies.resize(threads);
  pair_refs.resize(threads);
  share_sums.assign(threads, ShareSums{});
  if (static_cast<int>(batches.size()) < threads) batches.resize(threads);
  if (static_cast<int>(wall_batches.size()) < threads) wall_batches.resize(threads);
  const int ne = static_cast<int>(e.size());
  if (part.threads != threads || part.build != stats.neighbour_builds) partition_contacts(threads);
  const PairLaw* uniform = single_material >= 0 ? &sc.materials.law(single_material, single_material) : nullptr;
  if (contacts_done_size < threads) {
    contacts_done = std::make_unique<DoneMark[]>(threads);
    drift_done = std::make_unique<DoneMark[]>(threads);
    contacts_done_size = threads;
  }
  const bool track = nl.ref_x.size() == e.size();
  double disp2 = 0.0;
  long bad = -1;
  const int pass = force_pass = static_cast<int>(static_cast<unsigned>(force_pass) + 1u);  // wraps, never UB
  std::size_t n_contacts = 0;
  double worst = 0.0;
#pragma omp parallel num_threads(team) reduction(+ : n_contacts) reduction(max : worst, disp2, bad) if (parallel)
  {
  const int me = omp_get_thread_num(), team_now = omp_get_num_threads();
  // A drift here: each share's bodies by the thread that evaluates its contacts, all of a
  // thread's shares first (so that a team smaller than `threads` waits for no share it
  // has yet to take).
  if (drift)
    for (int tid = me; tid < threads; tid += team_now) {
      const auto [blo, bhi] = body_share(tid, threads);
      drift_bodies(blo, bhi, track, disp2, bad);
      drift_done[tid].publish(pass);
    }
  for (int tid = me; tid < threads; tid += team_now) {  // share tid, in order
    double kinetic = 0.0;
    ShareSums& sums = share_sums[tid];
    const int begin = part.first[tid], end = part.first[tid + 1];
    for (auto* buf : {&tf, &tt}) {
      auto& mine = (*buf)[tid];
      mine.resize(ne);
      std::fill(mine.begin() + begin, mine.begin() + part.written_end[tid], Eigen::Vector3d::Zero());
    }
    t_impulses[tid].v.clear();
    if (!batches[tid]) batches[tid] = std::make_unique<PairBatch>();  // first touched by its thread
    if (!wall_batches[tid]) wall_batches[tid] = std::make_unique<PairBatch>();
    Sink sink{tf[tid].data(), tt[tid].data(), &t_impulses[tid].v};
    sink.limit = sc.max_overlap;
    std::vector<MeshTouch> touches;
    std::vector<MeshContactMemory> memory;
    auto& pairs = pair_refs[tid].v;
    pairs.clear();
    if (drift) {
      // The rows whose partners are all this share's own first, in whole batches; then,
      // once the later shares they reach have drifted, the rest: the same batches as in
      // one pass.
      const int own = part.own_end[tid];
      collect_pairs(begin, own, pairs);
      const std::size_t ready = pairs.size() / PairBatch::kSize * PairBatch::kSize;
      pair_contacts(pairs.data(), ready, sink, *batches[tid], uniform);
      for (int th = tid + 1; th < threads && part.first[th] < part.written_end[tid]; ++th)
        drift_done[th].wait_for(pass);
      collect_pairs(own, end, pairs);
      pair_contacts(pairs.data() + ready, pairs.size() - ready, sink, *batches[tid], uniform);
    } else {
      collect_pairs(begin, end, pairs);
      pair_contacts(pairs.data(), pairs.size(), sink, *batches[tid], uniform);
    }
    plane_contacts(begin, end, sink, *wall_batches[tid]);
    mesh_contacts(begin, end, sink, *wall_batches[tid], touches, memory);
    contacts_done[tid].publish(pass);
    n_contacts += sink.contacts;
    worst = std::max(worst, sink.worst);
    // Per body, in a fixed order over threads: gravity + Σ element forces, and the
    // element torques plus arm × force about the centre of mass.
    // Plain spheres: element k is the body, no arm (the kick in blocks of kKickBlock
    // bodies, while the block's forces are in the L1 cache).
    auto sum_spheres = [&](int lo, int hi) {
      for (int c0 = lo; c0 < hi; c0 += kKickBlock) {
        const int c1 = std::min(hi, c0 + kKickBlock);
        const int k0 = body_first[c0], k1 = k0 + (c1 - c0);
        const int only = sole_writer(k0, k1);
        if (only >= 0) {  // most blocks: one thread wrote them all, none of the others any
          const Eigen::Vector3d* __restrict f = tf[only].data();
          const Eigen::Vector3d* __restrict tq = tt[only].data();
          for (int ib = c0, k = k0; ib < c1; ++ib, ++k) {
            b.force[ib] = b.mass[ib] * sc.gravity + f[k];  // = thread_sum's 0 + f[k]
            b.torque[ib] = tq[k];
          }
        } else {
          for (int ib = c0, k = k0; ib < c1; ++ib, ++k) {
            b.force[ib] = b.mass[ib] * sc.gravity + thread_sum(tf, k);
            b.torque[ib] = thread_sum(tt, k);
          }
        }
        if (kick > 0.0) {
          const KickResult r = kick_spheres(sphere_run(c0, c1, false), kick, &b.mass[c0]);
          kinetic += r.kinetic;
          sums.drift_v2 = std::max(sums.drift_v2, r.max_drift_v2);
        }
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
    for (int th = 0; th < tid; ++th) contacts_done[th].wait_for(pass);
    for_each_body(blo, bmid, sum_spheres, sum_general);
    gather_impulses(tid, blo, bhi);
    for (int ib : t_impulse_bodies[tid].v) {
      const double step = (b.impulse[ib].norm() * dt + b.shift[ib].norm()) * inv_mass[ib];
      sums.impulse_step = std::max(sums.impulse_step, std::isfinite(step) ? step : HUGE_VAL);
    }
    sums.kinetic = kinetic;
  }
  }
  if (drift) finish_drift(disp2, bad, t);
  contacts = n_contacts;
  impulse_bodies.clear();
  for (int th = 0; th < threads; ++th)
    impulse_bodies.insert(impulse_bodies.end(), t_impulse_bodies[th].v.begin(), t_impulse_bodies[th].v.end());
  if (kick > 0.0) {
    kinetic_now = 0.0;
    for (const ShareSums& s : share_sums) kinetic_now += s.kinetic;  // in share order, whatever the team
  }
  next_drift_bound = HUGE_VAL;
  if (kick > 0.0 && general_bodies.empty()) {  // |Δx| ≤ |v + F dt/2m| dt + (|J| dt + |S|)/m
    double v2 = 0.0, step = 0.0;
    for (const ShareSums& s : share_sums) v2 = std::max(v2, s.drift_v2), step = std::max(step, s.impulse_step);
    next_drift_bound = std::sqrt(v2) * dt + step;
    if (!std::isfinite(next_drift_bound)) next_drift_bound = HUGE_VAL;
  }
  if (worst > sc.max_overlap)
    throw Error(fmt::format("dem: blow-up at t = {:.6g} s: an overlap reached {:.0f} % of a sphere radius "
                            "(limit {:.0f} %); the time step {:.3g} s is probably too large for the stiffness, "
                            "or particles were inserted overlapping",
                            t, 100 * worst, 100 * sc.max_overlap, dt));
}

}  // namespace pb::dem
