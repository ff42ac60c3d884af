#pragma once
// Hertz–Mindlin forces for a batch of element pairs in structure-of-arrays form: the
// engine gathers up to kSize touching pairs, this evaluates them in one vectorised loop
// (the same per-contact law as evaluate_contact(), lane by lane), the engine scatters.
#include "pb/dem/materials.hpp"

namespace pb::dem {

struct PairBatch {
  static constexpr int kSize = 64;
  // in: x_i − x_j, radii, body masses, v_i − v_j (element centres), ω_i, ω_j, the law;
  // in/out: the tangential spring ξ.
  alignas(64) double dx[kSize], dy[kSize], dz[kSize], ri[kSize], rj[kSize], mi[kSize], mj[kSize];
  alignas(64) double dvx[kSize], dvy[kSize], dvz[kSize];
  alignas(64) double wix[kSize], wiy[kSize], wiz[kSize], wjx[kSize], wjy[kSize], wjz[kSize];
  alignas(64) double xix[kSize], xiy[kSize], xiz[kSize];
  alignas(64) double E_star[kSize], G_star[kSize], beta[kSize], mu[kSize], root_st_over_sn[kSize];
  const PairLaw* law[kSize];  ///< for the scatter (rolling friction); the kernel reads the arrays above
  // out: force on i, n × force (torque arms: −l_i and −l_j), |F_n| for rolling friction, the
  // lever lengths l = r − δ/2, the normal (j → i) and whether the pair touches (1/0).
  alignas(64) double fx[kSize], fy[kSize], fz[kSize], nfx[kSize], nfy[kSize], nfz[kSize];
  alignas(64) double fn[kSize], li[kSize], lj[kSize], nx[kSize], ny[kSize], nz[kSize], touching[kSize];
};

/// Evaluates lanes [0, n) of `b` (Hertz–Mindlin, γ = 0 laws only). Lanes that no longer
/// touch get zero force and a cleared ξ.
void hertz_mindlin_batch(PairBatch& b, int n, double dt);

}  // namespace pb::dem
