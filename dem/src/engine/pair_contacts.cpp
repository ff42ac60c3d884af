// Sphere–sphere contacts: the pairs of the neighbour list that touch, Hertz–Mindlin ones
// through the vectorised kernel (pair_batch.cpp), JKR ones one by one (evaluate_contact).
#include "engine_state.hpp"

namespace pb::dem {

/// Listed pairs of elements [begin, end) that touch or carry a history in use (pass 1 of
/// the contact loop): a branch-free filter, so that the evaluation loop that follows is not
/// broken by a mispredicted branch for every listed pair that is apart.
void Simulation::Impl::collect_pairs(int begin, int end, std::vector<PairRef>& out) const {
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
      n += (dx * dx + dy * dy + dz * dz <= sum_r * sum_r) | (active[k] != 0);  // <=: JKR bonds at δ = 0
    }
  }
  out.resize(n);
}

/// Adds one pair contact to the thread's sums: the force f on i and −f on j, the torques
/// about the element centres (−l n × f on both, l = r − δ/2 from centre to contact point),
/// and rolling friction on both.
void Simulation::Impl::add_pair_contact(int i, int j, const Eigen::Vector3d& f, const Eigen::Vector3d& nxf, const Eigen::Vector3d& n,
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
void Simulation::Impl::pair_contact(int i, int k, Sink& sink) {
  const int j = nl.j[k];
  const ElementPos& pi = xr[i];
  const ElementPos& pj = xr[j];
  const Eigen::Vector3d d(pi.x - pj.x, pi.y - pj.y, pi.z - pj.z);
  const double sum_r = pi.r + pj.r;
  const double d2 = d.squaredNorm();
  ContactHistory& h = nl.history[k];
  const PairLaw& law = sc.materials.law(elem_material[i], elem_material[j]);
  const double dist = std::sqrt(d2);
  const double delta = sum_r - dist;
  if (!h.bonded && contact_apart(delta, law)) {  // separated: the history ends
    h = ContactHistory{};
    nl.active[k] = 0;
    return;
  }
  const ElementKin& ki = kin[i];
  const ElementKin& kj = kin[j];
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
void Simulation::Impl::pair_contacts(const std::vector<PairRef>& pairs, Sink& sink, PairBatch& pb, const PairLaw* uniform) {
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

}  // namespace pb::dem
