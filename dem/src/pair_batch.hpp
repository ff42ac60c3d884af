#pragma once
// Hertz–Mindlin contacts for a batch of element pairs in structure-of-arrays form: the
// engine gathers up to kSize listed pairs, this evaluates them in one vectorised loop
// (the same per-contact law as evaluate_contact(), lane by lane, and the rolling torque of
// rolling_torque()), the engine adds the results to its force and torque sums.
#include "pb/dem/contact_law.hpp"

namespace pb::dem {

/// Element k's body acceleration over the last step, all forces: F/m + (J/m)/dt, from the
/// bodies' force and impulse sums (which a force pass rewrites only after the contacts that
/// read them).
struct BodyAccelerations {
  const int* body = nullptr;  ///< per element
  const Eigen::Vector3d *force = nullptr, *impulse = nullptr;
  const double* inv_mass = nullptr;
  double inv_dt = 0.0;
  Eigen::Vector3d of(int k) const {
    const int i = body[k];
    return force[i] * inv_mass[i] + (impulse[i] * inv_mass[i]) * inv_dt;
  }
};

struct PairBatch {
  /// Lanes per batch. At 64 (36 KB, more than the L1 data cache) the two-thread settled bed
  /// lost 15-20 % in 10 of 24 heap layouts while the VM's cores were far apart (a few bytes
  /// more or less allocated before the run decided it); at 32 (18 KB) it lost in none, and one
  /// thread runs as fast (docs/dem.md, stop 29).
  static constexpr int kSize = 32;
  // in: x_i − x_j, radii, body masses, v_i − v_j (element centres), ω_i, ω_j;
  // in/out: the tangential spring ξ.
  alignas(64) double dx[kSize], dy[kSize], dz[kSize], ri[kSize], rj[kSize], mi[kSize], mj[kSize];
  alignas(64) double dvx[kSize], dvy[kSize], dvz[kSize];
  alignas(64) double wix[kSize], wiy[kSize], wiz[kSize], wjx[kSize], wjy[kSize], wjz[kSize];
  alignas(64) double xix[kSize], xiy[kSize], xiz[kSize];
  // in, rolling friction (direction ω̂ from ω above): the torque caps |L|/dt, and for clump
  // elements (has = 1) the arm from the body centre to the element centre (the lever is then
  // |arm ∓ l n|).
  alignas(64) double capi[kSize], capj[kSize];
  // in, pair lanes: 1/|ω_i|, 1/|ω_j| (inverse_spin_rate(), 0 for no spin), found once per
  // element by the integrator (a wall lane finds its own from the spin relative to the wall).
  alignas(64) double iwi[kSize], iwj[kSize];
  alignas(64) double aix[kSize], aiy[kSize], aiz[kSize], ajx[kSize], ajy[kSize], ajz[kSize], hasi[kSize], hasj[kSize];
  // in: the law of each lane (E*, G*, β, μ, √(S_t/S_n), μ_r, γ); filled once when all lanes share one.
  alignas(64) double E_star[kSize], G_star[kSize], beta[kSize], mu[kSize], root_st_over_sn[kSize], mu_r[kSize];
  const PairLaw* uniform_law = nullptr;  ///< the law filled into every lane, if that was done
  // in, cohesive batches: jkr = 1 marks a JKR lane (γ > 0), with its bond (1/0) and where
  // its Newton steps start (jkr_start()); out: its new root √a (jkr_steps()).
  alignas(64) double jkr[kSize], jkr_bonded[kSize], jkr_root[kSize], gamma[kSize];
  // in, sub-stepped normal motion (substep = true): the elements' body accelerations over
  // the last step (all forces; read for the sub-stepped lanes only) and the lanes' elements
  // (ej: not read for a wall), whether the lane touched at the last force pass (1/0), its own
  // mean normal force then and its sub-stepped passes left (ContactHistory::fn_step,
  // sub_steps_left; in/out); out: sub-stepped (1/0), carries an impulse (1/0), and where it
  // carries one (else not written) the step's normal impulse on i (j: minus it) and its
  // displacement effect (kg m; substep_normal()'s m*(P − J dt) along n); the new mean normal
  // force. A sub-stepped lane's normal force is in these, not in f.
  BodyAccelerations acc;
  int ei[kSize], ej[kSize];
  alignas(64) double ongoing[kSize], fprev[kSize], steps_left[kSize], sub[kSize], impulse[kSize];
  alignas(64) double jx[kSize], jy[kSize], jz[kSize], px[kSize], py[kSize], pz[kSize], fstep[kSize];
  alignas(64) double jn[kSize];  // (internal) a take-back lane's normal impulse
  // out: force on i, torques on i and j about their element centres (contact force and
  // rolling friction), the overlap, and whether the pair touches (1/0).
  alignas(64) double fx[kSize], fy[kSize], fz[kSize];
  alignas(64) double tix[kSize], tiy[kSize], tiz[kSize], tjx[kSize], tjy[kSize], tjz[kSize];
  alignas(64) double delta[kSize], touching[kSize];

  /// Fills every lane's law arrays with `law` (for batches of one material pair).
  void fill_law(const PairLaw& law);
  /// Marks lane c a JKR lane (bond and start) or a Hertz one.
  void set_jkr(int c, bool is_jkr, bool bonded = false, double start = 1.0) {
    jkr[c] = is_jkr ? 1.0 : 0.0;
    jkr_bonded[c] = bonded ? 1.0 : 0.0;
    jkr_root[c] = start;
  }
  /// The marks of a batch being filled, written only once it has a JKR lane (`cohesive`:
  /// the kernel reads them only then): lane c a JKR lane, the lanes before it marked Hertz
  /// if it is the batch's first; or lane c a Hertz lane.
  void mark_jkr_lane(int c, bool& cohesive, bool bonded, double start) {
    if (!cohesive)
      for (int l = 0; l < c; ++l) set_jkr(l, false);
    set_jkr(c, true, bonded, start);
    cohesive = true;
  }
  void mark_hertz_lane(int c, bool cohesive) {
    if (cohesive) set_jkr(c, false);
  }
};

/// Evaluates lanes [0, n) of `b`: Hertz–Mindlin, and with `cohesive` the JKR lanes (jkr = 1)
/// from their given normal state. Lanes that do not touch get zero force and torque and a
/// cleared ξ. Returns how many lanes overlap by more than overlap_limit × the smaller
/// radius. `arms`: some lanes are clump elements (reads has/arm; without it every lever is
/// the sphere's own l = r − δ/2).
/// `substep`: the Hertz lanes of plain spheres (has = 0) take their normal motion from
/// substep_normal() over the coming step (JKR and clump lanes keep the force at this time).
int hertz_mindlin_batch(PairBatch& b, int n, double dt, double overlap_limit, bool arms = true, bool cohesive = false,
                        bool substep = false);

/// The same for element–wall contacts (plane and cylinder walls): per lane (dx, dy, dz) is
/// the unit normal from the wall to the element, rj the centre's distance to the wall, dv
/// the element's velocity minus the wall's; R* = ri and m* = mi (a wall of infinite radius
/// and mass); mj, ω_j, capj and the j arm are not read, nor tj written (a wall takes no
/// torque). The overlap limit is relative to ri.
int hertz_mindlin_wall_batch(PairBatch& b, int n, double dt, double overlap_limit, bool arms = true,
                             bool cohesive = false, bool substep = false);

}  // namespace pb::dem
