// Compiled for the baseline, AVX2 and AVX-512 (picked at load time), without FMA
// contraction, so every clone gives the same numbers; each lane runs the same law code
// (contact_normal_tangential) as the scalar evaluate_contact().
#include "pair_batch.hpp"

#include <algorithm>
#include <cmath>

#include "pb/dem/contact_law.hpp"
#include "vector_clones.hpp"

namespace pb::dem {

void PairBatch::fill_law(const PairLaw& law) {
  for (int c = 0; c < kSize; ++c) {
    E_star[c] = law.E_star, G_star[c] = law.G_star, beta[c] = law.beta, mu[c] = law.mu;
    root_st_over_sn[c] = law.root_st_over_sn, mu_r[c] = law.mu_r, gamma[c] = law.gamma;
  }
  uniform_law = &law;
}

namespace {

/// Steps per contact from which one force evaluation per step keeps the restitution within
/// 0.8 % for e = 0.1–0.9 (docs/dem.md), and 2.87⁵ (hertz_contact_time()'s factor).
constexpr double kResolvedSteps = 60.0;
constexpr double kHertzTime5 = 2.87 * 2.87 * 2.87 * 2.87 * 2.87;

/// Lane c's contact geometry: the unit normal (j → i; a wall: given, towards the element),
/// the overlap, R* and m* (a wall: the element's radius and mass).
struct LaneGeometry {
  double n[3], delta, R_eff, m_eff;
};
template <bool kWall>
[[gnu::always_inline]] inline LaneGeometry lane_geometry(const PairBatch& b, int c) {
  LaneGeometry g;
  if constexpr (kWall) {
    g.n[0] = b.dx[c], g.n[1] = b.dy[c], g.n[2] = b.dz[c];
    g.delta = b.ri[c] - b.rj[c];  // rj: the centre's distance to the wall
    g.R_eff = b.ri[c], g.m_eff = b.mi[c];
  } else {
    const double d2 = b.dx[c] * b.dx[c] + b.dy[c] * b.dy[c] + b.dz[c] * b.dz[c];
    const double dist = std::sqrt(d2);
    const double inv = 1.0 / dist;
    g.n[0] = b.dx[c] * inv, g.n[1] = b.dy[c] * inv, g.n[2] = b.dz[c] * inv;
    g.delta = b.ri[c] + b.rj[c] - dist;
    g.R_eff = b.ri[c] * b.rj[c] / (b.ri[c] + b.rj[c]), g.m_eff = b.mi[c] * b.mj[c] / (b.mi[c] + b.mj[c]);
  }
  return g;
}

/// The sub-stepped lanes of a batch (sub = 1): packed, their normal state found again from
/// the inputs (n, δ, δ' = −(v_i − v_j)·n: spin adds nothing along n, R*, m*, and g, the
/// other accelerations along n: the bodies' totals, read here for these lanes only, less the
/// contact's own last mean force), substep_normal() over them in one vectorised loop, and
/// the step's normal impulse m*J, displacement effect m*(P − J dt) and mean force back into
/// their lanes. A contact new at this pass (an impact: batch_lanes lets only those through)
/// is taken back to where it began, δ = 0 a time δ/δ' ago, and is sub-stepped for twice its
/// Hertz contact time at that speed (its whole impact, whatever its restitution).
template <bool kWall>
[[gnu::always_inline]] inline void substep_lanes(PairBatch& b, int n, double dt) {
  constexpr int kN = PairBatch::kSize;
  int lane[kN], m = 0;
  for (int c = 0; c < n; ++c)  // new contacts first, then the ones sub-stepped before
    if (b.sub[c] != 0.0 && b.ongoing[c] == 0.0) lane[m++] = c;
  const int onsets = m;
  for (int c = 0; c < n; ++c) {
    if (b.sub[c] != 0.0 && b.ongoing[c] != 0.0) lane[m++] = c;
    if (b.sub[c] == 0.0 && b.impulse[c] != 0.0) {  // the take-back after the last sub-stepped pass
      const LaneGeometry lg = lane_geometry<kWall>(b, c);
      b.jx[c] = b.jn[c] * lg.n[0], b.jy[c] = b.jn[c] * lg.n[1], b.jz[c] = b.jn[c] * lg.n[2];
      b.px[c] = 0.0, b.py[c] = 0.0, b.pz[c] = 0.0;
    }
  }
  if (m == 0) return;
  // + kPad: the continuing lanes run in whole vectors (a batch has a few at a time; each is a
  // long dependent chain, so one vector of them costs about what one lane alone does).
  constexpr int kPad = 8;
  alignas(64) double E[kN + kPad], beta[kN + kPad], R[kN + kPad], mass[kN + kPad], d0[kN + kPad], rate[kN + kPad],
      g[kN + kPad], fresh[kN], nx[kN], ny[kN], nz[kN];
  alignas(64) double J[kN + kPad], P[kN + kPad];
  for (int k = 0; k < m; ++k) {
    const int c = lane[k];
    const LaneGeometry lg = lane_geometry<kWall>(b, c);
    const double* nrm = lg.n;
    R[k] = lg.R_eff, mass[k] = lg.m_eff;
    const Eigen::Vector3d n_vec(nrm[0], nrm[1], nrm[2]);
    double ga = b.acc.of(b.ei[c]).dot(n_vec);
    if constexpr (!kWall) ga -= b.acc.of(b.ej[c]).dot(n_vec);
    fresh[k] = b.ongoing[c] == 0.0 ? 1.0 : 0.0;
    E[k] = b.E_star[c], beta[k] = b.beta[c], d0[k] = lg.delta;
    rate[k] = -(b.dvx[c] * nrm[0] + b.dvy[c] * nrm[1] + b.dvz[c] * nrm[2]);
    g[k] = -ga + (fresh[k] != 0.0 ? 0.0 : b.fprev[c]) / mass[k];
    nx[k] = nrm[0], ny[k] = nrm[1], nz[k] = nrm[2];
  }
  for (int k = 0; k < onsets; ++k) {  // δ' > 0 (an impact), from δ = 0 a time τ = δ/δ' ago
    const double back = d0[k] / rate[k];
    const double tau = back < dt ? back : dt;
    const NormalMotion nm = substep_normal<8, true>(E[k], beta[k], R[k], mass[k], d0[k] - rate[k] * tau, rate[k], g[k], dt + tau);
    J[k] = nm.J, P[k] = nm.P;
  }
  const int padded = m > onsets ? onsets + (m - onsets + kPad - 1) / kPad * kPad : m;
  for (int k = m; k < padded; ++k)  // copies of the last lane, their results unused
    E[k] = E[m - 1], beta[k] = beta[m - 1], R[k] = R[m - 1], mass[k] = mass[m - 1], d0[k] = d0[m - 1],
    rate[k] = rate[m - 1], g[k] = g[m - 1];
  for (int k = onsets; k < padded; ++k) {
    const NormalMotion nm = substep_normal<4, false>(E[k], beta[k], R[k], mass[k], d0[k], rate[k], g[k], dt);
    J[k] = nm.J, P[k] = nm.P;
  }
  for (int k = 0; k < m; ++k) {
    const int c = lane[k];
    const double jn = mass[k] * J[k], pn = mass[k] * (P[k] - dt * J[k]);
    b.jx[c] = jn * nx[k], b.jy[c] = jn * ny[k], b.jz[c] = jn * nz[k];
    b.px[c] = pn * nx[k], b.py[c] = pn * ny[k], b.pz[c] = pn * nz[k];
    b.fstep[c] = jn / dt;
    if (fresh[k] != 0.0) {
      const double speed = std::max(std::abs(rate[k]), 1e-6 * R[k] / dt);  // creeping contacts: a bounded count
      b.steps_left[c] = std::ceil(2.0 * hertz_contact_time(mass[k], R[k], E[k], speed) / dt) - 1.0;
    }
  }
}

/// kWall: lanes are element–wall contacts (see hertz_mindlin_wall_batch): the normal is
/// given, R* and m* are the element's, and the wall takes no torque.
/// kCohesive: lanes with jkr = 1 take their normal state from the batch (JKR).
/// kSub: plain Hertz sphere lanes' normal motion sub-stepped (substep_normal()).
template <bool kArms, bool kWall, bool kCohesive, bool kSub>
[[gnu::always_inline]] inline int batch_lanes(PairBatch& b, int n, double dt, double overlap_limit) {
  int over = 0;
  for (int c = 0; c < n; ++c) {
    const LaneGeometry lg = lane_geometry<kWall>(b, c);
    const double* nrm = lg.n;
    const double delta = lg.delta, R_eff = lg.R_eff, m_eff = lg.m_eff;
    const bool jkr = kCohesive && b.jkr[c] != 0.0;
    JkrNormal jn;
    if constexpr (kCohesive) {
      jn = jkr_steps(delta, R_eff, b.E_star[c], b.gamma[c], b.jkr_bonded[c] != 0.0, b.jkr_root[c]);  // Hertz lanes: γ = 0, unused
      b.jkr_root[c] = jn.root;
    }
    const bool touching = (jkr & jn.touching) | (!jkr & (delta > 0.0));  // not a select of bools: those do not vectorise
    const double overlap = touching && !jkr ? delta : 0.0;
    const double li = b.ri[c] - 0.5 * delta, lj = kWall ? 0.0 : b.rj[c] - 0.5 * delta;  // centre → contact point
    // v_rel = (v_i − v_j) − (l_i ω_i + l_j ω_j) × n  (a wall: v_j its velocity, ω_j = 0)
    double ax = li * b.wix[c], ay = li * b.wiy[c], az = li * b.wiz[c];
    if constexpr (!kWall) ax += lj * b.wjx[c], ay += lj * b.wjy[c], az += lj * b.wjz[c];
    const double v[3] = {b.dvx[c] - (ay * nrm[2] - az * nrm[1]), b.dvy[c] - (az * nrm[0] - ax * nrm[2]),
                         b.dvz[c] - (ax * nrm[1] - ay * nrm[0])};
    const double a_hertz = std::sqrt(R_eff * overlap);
    const double fel_hertz = 4.0 / 3.0 * b.E_star[c] * a_hertz * overlap;  // = 4/3 E* √R* δ^{3/2}
    const double a = jkr ? jn.a : a_hertz, fn_el = jkr ? jn.fn_el : fel_hertz;
    const double f_rep = jkr ? jn.f_rep : -1.0;  // < 0: the friction cap is |F_n| (Hertz)
    double xi[3] = {b.xix[c], b.xiy[c], b.xiz[c]}, ft[3], f_cap;
    const double fn = contact_normal_tangential<kCohesive>(b.E_star[c], b.G_star[c], b.beta[c], b.mu[c],
                                                           b.root_st_over_sn[c], a, fn_el, f_rep, m_eff, dt, nrm, v, xi, ft, f_cap);
    // Sub-stepped lanes (kSub): plain Hertz spheres from a contact's first touch for
    // sub_steps_left passes (an impact's duration, set by substep_lanes); their normal motion
    // comes from substep_lanes() below, their force here is the tangential one. The pass
    // after the last sub-stepped one takes back the half step of force the kick it ends
    // then adds over the sub-stepped step (−F_n dt/2).
    bool sub = false;
    if constexpr (kSub) {
      bool eligible = !jkr && touching;
      if constexpr (kArms) eligible = eligible && b.hasi[c] == 0.0 && (kWall || b.hasj[c] == 0.0);
      const bool fresh = b.ongoing[c] == 0.0;
      const double left = b.steps_left[c];
      const double rate = -(b.dvx[c] * nrm[0] + b.dvy[c] * nrm[1] + b.dvz[c] * nrm[2]);  // δ'
      // A new contact is sub-stepped if one evaluation per step would resolve it poorly:
      // its Hertz contact time at this δ' under kResolvedSteps steps (hertz_contact_time()
      // raised to the fifth power, no pow in a lane); a slower one stays per step throughout.
      const double nd = kResolvedSteps * dt, nd5 = nd * nd * nd * nd * nd;
      const bool impact = rate * R_eff * b.E_star[c] * b.E_star[c] * nd5 > kHertzTime5 * m_eff * m_eff;
      sub = eligible && (fresh ? impact : left > 0.0);
      const double jimp = eligible && !fresh && left == 0.0 ? -0.5 * dt * fn : 0.0;
      b.steps_left[c] = sub ? left - 1.0 : -1.0;
      b.sub[c] = sub ? 1.0 : 0.0;
      b.impulse[c] = (sub || jimp != 0.0) ? 1.0 : 0.0;
      b.jn[c] = jimp;  // substep_lanes() makes the impulse lanes' J and P
      b.fstep[c] = 0.0;
    }
    const double fn_now = sub ? 0.0 : fn;
    const double f[3] = {touching ? fn_now * nrm[0] + ft[0] : 0.0, touching ? fn_now * nrm[1] + ft[1] : 0.0,
                         touching ? fn_now * nrm[2] + ft[2] : 0.0};
    b.fx[c] = f[0];
    b.fy[c] = f[1];
    b.fz[c] = f[2];
    b.xix[c] = touching ? xi[0] : 0.0;
    b.xiy[c] = touching ? xi[1] : 0.0;
    b.xiz[c] = touching ? xi[2] : 0.0;
    // Torques about the element centres: −l n × F (l_i along −n from i, l_j along n from j),
    // and rolling friction −μ_r |F_n| R ω̂ with R from the body centre to the contact point.
    const double nf[3] = {nrm[1] * f[2] - nrm[2] * f[1], nrm[2] * f[0] - nrm[0] * f[2], nrm[0] * f[1] - nrm[1] * f[0]};
    double lever_i = li, lever_j = lj;
    if constexpr (kArms) {
      const double pix = b.aix[c] - li * nrm[0], piy = b.aiy[c] - li * nrm[1], piz = b.aiz[c] - li * nrm[2];
      lever_i = b.hasi[c] != 0.0 ? std::sqrt(pix * pix + piy * piy + piz * piz) : li;
      if constexpr (!kWall) {
        const double pjx = b.ajx[c] + lj * nrm[0], pjy = b.ajy[c] + lj * nrm[1], pjz = b.ajz[c] + lj * nrm[2];
        lever_j = b.hasj[c] != 0.0 ? std::sqrt(pjx * pjx + pjy * pjy + pjz * pjz) : lj;
      }
    }
    const double fn_abs = touching ? f_cap : 0.0;
    const double mag_i = rolling_torque_magnitude(b.mu_r[c], fn_abs, lever_i, b.capi[c]);
    // ω̂ = ω/|ω| (spin_direction), scaled by the magnitude: −mag ω̂.
    // A wall: ω relative to the wall's own (wj: its spin, 0 unless it turns).
    const double rx = kWall ? b.wix[c] - b.wjx[c] : b.wix[c], ry = kWall ? b.wiy[c] - b.wjy[c] : b.wiy[c],
                 rz = kWall ? b.wiz[c] - b.wjz[c] : b.wiz[c];
    const double si = mag_i * (kWall ? inverse_spin_rate(rx * rx + ry * ry + rz * rz) : b.iwi[c]);
    b.tix[c] = -si * rx - li * nf[0];
    b.tiy[c] = -si * ry - li * nf[1];
    b.tiz[c] = -si * rz - li * nf[2];
    if constexpr (!kWall) {
      const double mag_j = rolling_torque_magnitude(b.mu_r[c], fn_abs, lever_j, b.capj[c]);
      const double sj = mag_j * b.iwj[c];
      b.tjx[c] = -sj * b.wjx[c] - lj * nf[0];
      b.tjy[c] = -sj * b.wjy[c] - lj * nf[1];
      b.tjz[c] = -sj * b.wjz[c] - lj * nf[2];
    }
    b.delta[c] = delta;
    b.touching[c] = touching ? 1.0 : 0.0;
    over += touching && delta > overlap_limit * (kWall ? b.ri[c] : std::min(b.ri[c], b.rj[c]));
  }
  // Most batches have no impulse lane (none sub-stepped, none ending its sub-steps): their
  // lanes are then not scanned again.
  if constexpr (kSub) {
    int impulses = 0;
    for (int c = 0; c < n; ++c) impulses += b.impulse[c] != 0.0;
    if (impulses > 0) substep_lanes<kWall>(b, n, dt);
  }
  return over;
}

#define PB_BATCH_CLONE(name, arms, wall, cohesive)                                                  \
  PB_VECTOR_CLONES int name(PairBatch& b, int n, double dt, double overlap_limit) {                  \
    return batch_lanes<arms, wall, cohesive, false>(b, n, dt, overlap_limit);                       \
  }                                                                                                  \
  PB_VECTOR_CLONES int name##_sub(PairBatch& b, int n, double dt, double overlap_limit) {           \
    return batch_lanes<arms, wall, cohesive, true>(b, n, dt, overlap_limit);                        \
  }
PB_BATCH_CLONE(batch_spheres, false, false, false)
PB_BATCH_CLONE(batch_with_arms, true, false, false)
PB_BATCH_CLONE(batch_walls, false, true, false)
PB_BATCH_CLONE(batch_walls_with_arms, true, true, false)
PB_BATCH_CLONE(cohesive_spheres, false, false, true)
PB_BATCH_CLONE(cohesive_with_arms, true, false, true)
PB_BATCH_CLONE(cohesive_walls, false, true, true)
PB_BATCH_CLONE(cohesive_walls_with_arms, true, true, true)
#undef PB_BATCH_CLONE

}  // namespace

int hertz_mindlin_wall_batch(PairBatch& b, int n, double dt, double overlap_limit, bool arms, bool cohesive,
                             bool substep) {
  if (substep) {
    if (cohesive) return arms ? cohesive_walls_with_arms_sub(b, n, dt, overlap_limit) : cohesive_walls_sub(b, n, dt, overlap_limit);
    return arms ? batch_walls_with_arms_sub(b, n, dt, overlap_limit) : batch_walls_sub(b, n, dt, overlap_limit);
  }
  if (cohesive) return arms ? cohesive_walls_with_arms(b, n, dt, overlap_limit) : cohesive_walls(b, n, dt, overlap_limit);
  return arms ? batch_walls_with_arms(b, n, dt, overlap_limit) : batch_walls(b, n, dt, overlap_limit);
}

int hertz_mindlin_batch(PairBatch& b, int n, double dt, double overlap_limit, bool arms, bool cohesive, bool substep) {
  if (substep) {
    if (cohesive) return arms ? cohesive_with_arms_sub(b, n, dt, overlap_limit) : cohesive_spheres_sub(b, n, dt, overlap_limit);
    return arms ? batch_with_arms_sub(b, n, dt, overlap_limit) : batch_spheres_sub(b, n, dt, overlap_limit);
  }
  if (cohesive) return arms ? cohesive_with_arms(b, n, dt, overlap_limit) : cohesive_spheres(b, n, dt, overlap_limit);
  return arms ? batch_with_arms(b, n, dt, overlap_limit) : batch_spheres(b, n, dt, overlap_limit);
}

}  // namespace pb::dem
