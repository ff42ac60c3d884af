// Sphere–sphere contacts: the pairs of the neighbour list that touch (or hold a JKR bond),
// through the vectorised kernel (pair_batch.cpp).
#include "engine_state.hpp"

namespace pb::dem {

/// Listed pairs of elements [begin, end) that touch or carry a history in use (pass 1 of
/// the contact loop), appended to `out`: a branch-free filter, so that the evaluation loop that follows is not
/// broken by a mispredicted branch for every listed pair that is apart.
void Simulation::Impl::collect_pairs(int begin, int end, std::vector<PairRef>& out) const {
  std::size_t n = out.size();
  out.resize(n + (nl.offset[end] - nl.offset[begin]));
  // Raw pointers: the compiler may then keep them in registers (a byte store could alias
  // a vector's own pointers, so operator[] reloads them).
  const ElementPos* __restrict x = xr.data();
  const int* __restrict offset = nl.offset.data();
  const int* __restrict partner = nl.j.data();
  const std::uint8_t* __restrict active = nl.active.data();
  PairRef* __restrict o = out.data();
  for (int i = begin; i < end; ++i) {
    const ElementPos pi = x[i];
    for (int k = offset[i], stop = offset[i + 1]; k < stop; ++k) {
      const ElementPos& pj = x[partner[k]];
      const double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z, sum_r = pi.r + pj.r;
      o[n] = {i, k};
      n += (dx * dx + dy * dy + dz * dz <= sum_r * sum_r) | (active[k] != 0);  // <=: JKR bonds at δ = 0
    }
  }
  out.resize(n);
}

/// Contacts of the collected pairs, gathered into batches and evaluated by the vectorised
/// kernel (forces, torques and rolling friction); a JKR pair's normal state (bond, contact
/// radius) is found here, as the gather reads its history; the results added to the sums
/// in the pairs' order. `uniform`: the one law of every pair when all bodies are of one
/// material (no per-lane law).
void Simulation::Impl::pair_contacts(const PairRef* pairs, std::size_t np, Sink& sink, PairBatch& pb,
                                     const PairLaw* uniform) {
  const ElementPos* __restrict x = xr.data();
  const ElementKin* __restrict ek = kin.data();
  const double* __restrict w_inv = spin_inv.data();
  const int* __restrict partner = nl.j.data();
  ContactHistory* __restrict hist = nl.history.data();
  std::uint8_t* __restrict active = nl.active.data();
  Eigen::Vector3d* __restrict F = sink.F;
  Eigen::Vector3d* __restrict T = sink.T;
  if (!uniform) pb.uniform_law = nullptr;
  else if (pb.uniform_law != uniform) pb.fill_law(*uniform);
  pb.acc = body_accelerations();
  const bool arms = !general_bodies.empty();  // some elements belong to clumps
  std::size_t contacts = 0;  // counted here, not in the sink: stores to F and T could alias it
  for (std::size_t start = 0; start < np;) {
    int n = 0;
    bool cohesive = false;
    // The batch's lanes (their elements straight into the batch's ei, ej), then their inputs
    // in short loops of a few fields each (one loop gathering them all keeps more live values
    // than there are registers). Their cost follows their stores, so a JKR mark is stored only
    // in batches with a JKR lane (PairBatch::mark_jkr_lane).
    int* const lane_i = pb.ei;
    int* const lane_j = pb.ej;
    int lane_k[PairBatch::kSize];
    for (; start < np && n < PairBatch::kSize; ++start) {
      const int i = pairs[start].i, k = pairs[start].k, j = partner[k];
      const PairLaw& law = uniform ? *uniform : sc.materials.law(elem_material[i], elem_material[j]);
      if (law.gamma > 0.0) {  // JKR
        const ElementPos& pi = x[i];
        const ElementPos& pj = x[j];
        ContactHistory& h = hist[k];
        const double R_eff = pi.r * pj.r / (pi.r + pj.r);
        auto overlap = [&] {  // as the kernel computes it
          const double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
          return pi.r + pj.r - std::sqrt(dx * dx + dy * dy + dz * dz);
        };
        if (!h.bonded && overlap() < 0.0) {  // listed as touching by d² <= (r_i + r_j)², yet apart
          h = ContactHistory{};
          active[k] = 0;
          continue;
        }
        pb.mark_jkr_lane(n, cohesive, h.bonded, jkr_start(h, R_eff, law.E_star, law.gamma, overlap));
      } else {
        pb.mark_hertz_lane(n, cohesive);
      }
      if (!uniform) {
        pb.E_star[n] = law.E_star, pb.G_star[n] = law.G_star, pb.beta[n] = law.beta, pb.mu[n] = law.mu;
        pb.root_st_over_sn[n] = law.root_st_over_sn, pb.mu_r[n] = law.mu_r, pb.gamma[n] = law.gamma;
      }
      lane_i[n] = i, lane_j[n] = j, lane_k[n] = k;
      ++n;
    }
    for (int c = 0; c < n; ++c) {
      const ElementPos& pi = x[lane_i[c]];
      const ElementPos& pj = x[lane_j[c]];
      pb.dx[c] = pi.x - pj.x, pb.dy[c] = pi.y - pj.y, pb.dz[c] = pi.z - pj.z;
      pb.ri[c] = pi.r, pb.rj[c] = pj.r;
    }
    for (int c = 0; c < n; ++c) {
      const ElementKin& ki = ek[lane_i[c]];
      const ElementKin& kj = ek[lane_j[c]];
      pb.mi[c] = ki.m, pb.mj[c] = kj.m;
      pb.dvx[c] = ki.v.x() - kj.v.x(), pb.dvy[c] = ki.v.y() - kj.v.y(), pb.dvz[c] = ki.v.z() - kj.v.z();
      pb.wix[c] = ki.w.x(), pb.wiy[c] = ki.w.y(), pb.wiz[c] = ki.w.z();
      pb.wjx[c] = kj.w.x(), pb.wjy[c] = kj.w.y(), pb.wjz[c] = kj.w.z();
      pb.capi[c] = ki.roll_cap, pb.capj[c] = kj.roll_cap;
      pb.iwi[c] = w_inv[lane_i[c]], pb.iwj[c] = w_inv[lane_j[c]];
    }
    for (int c = 0; c < n; ++c) {
      const Eigen::Vector3d& xi = hist[lane_k[c]].xi;
      pb.xix[c] = xi.x(), pb.xiy[c] = xi.y(), pb.xiz[c] = xi.z();
    }
    if (sc.substep_normal)
      for (int c = 0; c < n; ++c) {
        const int k = lane_k[c];
        pb.ongoing[c] = active[k], pb.fprev[c] = hist[k].fn_step, pb.steps_left[c] = hist[k].sub_steps_left;
      }
    if (arms)
      for (int c = 0; c < n; ++c) {
        const int i = lane_i[c], j = lane_j[c];
        pb.hasi[c] = elem_has_arm[i], pb.hasj[c] = elem_has_arm[j];
        if (elem_has_arm[i]) pb.aix[c] = elem_arm[i].x(), pb.aiy[c] = elem_arm[i].y(), pb.aiz[c] = elem_arm[i].z();
        if (elem_has_arm[j]) pb.ajx[c] = elem_arm[j].x(), pb.ajy[c] = elem_arm[j].y(), pb.ajz[c] = elem_arm[j].z();
      }
    if (hertz_mindlin_batch(pb, n, dt, sink.limit, arms, cohesive, sc.substep_normal) > 0)
      for (int c = 0; c < n; ++c)
        if (pb.touching[c] != 0.0) sink.overlap(pb.delta[c], std::min(pb.ri[c], pb.rj[c]));
    for (int c = 0; c < n; ++c) {
      const int i = lane_i[c], j = lane_j[c], k = lane_k[c];
      const bool touching = pb.touching[c] != 0.0;
      if (cohesive && pb.jkr[c] != 0.0) jkr_keep(hist[k], touching, pb.jkr_root[c]);
      hist[k].xi = {pb.xix[c], pb.xiy[c], pb.xiz[c]};
      active[k] = touching;
      if (!touching) continue;
      ++contacts;
      F[i] += Eigen::Vector3d(pb.fx[c], pb.fy[c], pb.fz[c]);
      F[j] -= Eigen::Vector3d(pb.fx[c], pb.fy[c], pb.fz[c]);
      T[i] += Eigen::Vector3d(pb.tix[c], pb.tiy[c], pb.tiz[c]);
      T[j] += Eigen::Vector3d(pb.tjx[c], pb.tjy[c], pb.tjz[c]);
      if (sc.substep_normal) {
        hist[k].fn_step = static_cast<float>(pb.fstep[c]);
        hist[k].sub_steps_left = static_cast<std::int32_t>(pb.steps_left[c]);
        if (pb.impulse[c] == 0.0) continue;
        const Eigen::Vector3d J(pb.jx[c], pb.jy[c], pb.jz[c]), P(pb.px[c], pb.py[c], pb.pz[c]);
        sink.impulse(i, J, P);
        sink.impulse(j, -J, -P);
      }
    }
  }
  sink.contacts += contacts;
}

}  // namespace pb::dem
