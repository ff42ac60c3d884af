// Compiled like pair_batch.cpp: target clones for the baseline, AVX2 and AVX-512, no FMA
// contraction, so every clone rounds exactly like the engine's scalar body path.
#include "sphere_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pb/dem/contact_law.hpp"
#include "vector_clones.hpp"

namespace pb::dem {
namespace {

constexpr double kMax = std::numeric_limits<double>::max();  // |s| <= kMax: finite (false for inf and NaN)

/// kick_drift_spheres on m ≤ kSphereChunk bodies; d2 and finite get one entry per body. Two
/// passes: the per-component updates as flat loops over 3m doubles (the compiler vectorises
/// them without shuffles), then per body the orientation and the element records.
PB_VECTOR_CLONES void kick_drift_chunk(int m, double dt, double* __restrict v, double* __restrict L,
                                       double* __restrict x, double* __restrict q,
                                       const double* __restrict force, const double* __restrict torque,
                                       const double* __restrict inv_mass, const double* __restrict inv_inertia,
                                       const double* __restrict I, double* __restrict ex, const double* __restrict ref_x,
                                       ElementPos* __restrict xr,
                                       ElementKin* __restrict kin, double* __restrict spin_inv,
                                       double* __restrict d2, double* __restrict finite) {
  const double h = 0.5 * dt;
  alignas(64) double hm[3 * kSphereChunk], ii3[3 * kSphereChunk], rv[3 * kSphereChunk],
      rw[3 * kSphereChunk], dx[3 * kSphereChunk];
  for (int i = 0; i < m; ++i) {
    hm[3 * i] = hm[3 * i + 1] = hm[3 * i + 2] = 0.5 * dt * inv_mass[i];
    ii3[3 * i] = ii3[3 * i + 1] = ii3[3 * i + 2] = inv_inertia[i];
  }
  for (int c = 0; c < 3 * m; ++c) {
    const double f = force[c], t = torque[c], ii = ii3[c];
    const double vc = v[c] + f * hm[c];  // kick by dt/2
    const double Lc = L[c] + t * h;
    const double xc = x[c] + vc * dt;  // drift
    v[c] = vc;
    L[c] = Lc;  // ω = L/I: the final kick writes it (here only the orientation needs it)
    x[c] = xc;
    ex[c] = xc;
    dx[c] = xc - ref_x[c];
    rv[c] = vc + f * hm[c];        // velocity and spin predicted at the force time
    rw[c] = (Lc + h * t) * ii;
  }
  // Per body, in separate simple loops (one long loop body spills and shuffles more than
  // these do together).
  if (q) {  // the orientation, if tracked
    for (int i = 0; i < m; ++i) {  // q̇ = ½ (0, ω) q, first order, renormalised
      const double a0 = h * (L[3 * i] * inv_inertia[i]), a1 = h * (L[3 * i + 1] * inv_inertia[i]),
                   a2 = h * (L[3 * i + 2] * inv_inertia[i]);
      const double qx = q[4 * i], qy = q[4 * i + 1], qz = q[4 * i + 2], qw = q[4 * i + 3];
      const double nx = qx + (a0 * qw + a1 * qz - a2 * qy), ny = qy + (a1 * qw + a2 * qx - a0 * qz);
      const double nz = qz + (a2 * qw + a0 * qy - a1 * qx), nw = qw - (a0 * qx + a1 * qy + a2 * qz);
      const double qs = 1.0 / std::sqrt(nx * nx + ny * ny + nz * nz + nw * nw);
      q[4 * i] = nx * qs;
      q[4 * i + 1] = ny * qs;
      q[4 * i + 2] = nz * qs;
      q[4 * i + 3] = nw * qs;
    }
  }
  for (int i = 0; i < m; ++i) {
    const double* xi = x + 3 * i;
    const double* vi = v + 3 * i;
    finite[i] = int{std::abs(xi[0] + xi[1] + xi[2]) <= kMax} & int{std::abs(vi[0] + vi[1] + vi[2]) <= kMax};
    d2[i] = dx[3 * i] * dx[3 * i] + dx[3 * i + 1] * dx[3 * i + 1] + dx[3 * i + 2] * dx[3 * i + 2];
  }
  for (int i = 0; i < m; ++i) {  // the element record at the force time
    xr[i].x = x[3 * i];
    xr[i].y = x[3 * i + 1];
    xr[i].z = x[3 * i + 2];
  }
  for (int i = 0; i < m; ++i) {
    const double* w = rw + 3 * i;
    const double w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    for (int d = 0; d < 3; ++d) {
      kin[i].v[d] = rv[3 * i + d];
      kin[i].w[d] = w[d];
    }
    kin[i].roll_cap = std::sqrt(w2) * I[i] / dt;  // |L| = I|ω| at the force time, over dt
    spin_inv[i] = inverse_spin_rate(w2);          // once per element, not in each of its contacts
  }
}

PB_VECTOR_CLONES void kick_chunk(int m, double h, double* __restrict v, double* __restrict L,
                                 double* __restrict omega, const double* __restrict force,
                                 const double* __restrict torque, const double* __restrict inv_mass,
                                 const double* __restrict inv_inertia, const double* __restrict mass,
                                 double* __restrict energy, double* __restrict drift_v2) {
  for (int i = 0; i < m; ++i) {
    const double hm = h * inv_mass[i], ii = inv_inertia[i];
    double v2 = 0.0, wl = 0.0, p2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double vd = v[3 * i + d] + force[3 * i + d] * hm;
      const double Ld = L[3 * i + d] + torque[3 * i + d] * h;
      const double wd = Ld * ii;
      const double pd = vd + force[3 * i + d] * hm;  // the next drift's velocity
      v[3 * i + d] = vd;
      L[3 * i + d] = Ld;
      omega[3 * i + d] = wd;
      v2 += vd * vd;
      wl += wd * Ld;
      p2 += pd * pd;
    }
    energy[i] = 0.5 * mass[i] * v2 + 0.5 * wl;
    drift_v2[i] = p2;
  }
}

}  // namespace

DriftResult kick_drift_spheres(const SphereRun& s, double dt) {
  DriftResult out;
  double d2[kSphereChunk], finite[kSphereChunk];
  for (int c = 0; c < s.n; c += kSphereChunk) {
    const int m = std::min(kSphereChunk, s.n - c);
    const double* ref_x = s.ref_x ? s.ref_x + 3 * c : s.force + 3 * c;  // untracked: any read-only array
    kick_drift_chunk(m, dt, s.v + 3 * c, s.L + 3 * c, s.x + 3 * c, s.q ? s.q + 4 * c : nullptr,
                     s.force + 3 * c, s.torque + 3 * c, s.inv_mass + c, s.inv_inertia + c, s.inertia + c,
                     s.ex + 3 * c, ref_x, s.xr + c, s.kin + c, s.spin_inv + c, d2, finite);
    for (int i = 0; i < m; ++i) {
      if (s.ref_x) out.max_disp2 = std::max(out.max_disp2, d2[i]);
      if (finite[i] == 0.0 && out.first_bad < 0) out.first_bad = c + i;
    }
  }
  return out;
}

KickResult kick_spheres(const SphereRun& s, double h, const double* mass) {
  double energy[kKickBlock], drift_v2[kKickBlock];
  KickResult out;
  for (int c = 0; c < s.n; c += kKickBlock) {
    const int m = std::min(kKickBlock, s.n - c);
    kick_chunk(m, h, s.v + 3 * c, s.L + 3 * c, s.omega + 3 * c, s.force + 3 * c, s.torque + 3 * c, s.inv_mass + c,
               s.inv_inertia + c, mass + c, energy, drift_v2);
    // The energies in four running sums in a fixed order (one chain of dependent
    // additions, 4 cycles per body, would take about as long as the kick itself).
    double part[4] = {0.0, 0.0, 0.0, 0.0};
    int i = 0;
    for (; i + 4 <= m; i += 4)
      for (int l = 0; l < 4; ++l) part[l] += energy[i + l];
    for (; i < m; ++i) part[0] += energy[i];
    out.kinetic += (part[0] + part[1]) + (part[2] + part[3]);
    for (i = 0; i < m; ++i)
      if (!(drift_v2[i] <= out.max_drift_v2))  // larger, or not a number: no bound
        out.max_drift_v2 = drift_v2[i] > out.max_drift_v2 ? drift_v2[i] : HUGE_VAL;
  }
  return out;
}

}  // namespace pb::dem
