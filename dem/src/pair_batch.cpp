// Compiled for the baseline, AVX2 and AVX-512 (picked at load time), without FMA
// contraction, so every clone gives the same numbers; each lane runs the same law code
// (contact_normal_tangential) as the scalar evaluate_contact().
#include "pair_batch.hpp"

#include "pb/dem/contact_law.hpp"

namespace pb::dem {

#if defined(__x86_64__) && defined(__GNUC__)
#define PB_VECTOR_CLONES __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define PB_VECTOR_CLONES  // other targets: the compiler's own vector width
#endif

PB_VECTOR_CLONES void hertz_mindlin_batch(PairBatch& b, int n, double dt) {
  for (int c = 0; c < n; ++c) {
    const double d2 = b.dx[c] * b.dx[c] + b.dy[c] * b.dy[c] + b.dz[c] * b.dz[c];
    const double dist = std::sqrt(d2);
    const double inv = 1.0 / dist;
    const double nrm[3] = {b.dx[c] * inv, b.dy[c] * inv, b.dz[c] * inv};
    const double sum_r = b.ri[c] + b.rj[c];
    const double delta = sum_r - dist;
    const bool touching = delta > 0.0;
    const double overlap = touching ? delta : 0.0;
    const double li = b.ri[c] - 0.5 * delta, lj = b.rj[c] - 0.5 * delta;  // centre → contact point
    // v_rel = (v_i − v_j) − (l_i ω_i + l_j ω_j) × n
    const double ax = li * b.wix[c] + lj * b.wjx[c], ay = li * b.wiy[c] + lj * b.wjy[c], az = li * b.wiz[c] + lj * b.wjz[c];
    const double v[3] = {b.dvx[c] - (ay * nrm[2] - az * nrm[1]), b.dvy[c] - (az * nrm[0] - ax * nrm[2]),
                         b.dvz[c] - (ax * nrm[1] - ay * nrm[0])};
    const double R_eff = b.ri[c] * b.rj[c] / sum_r;
    const double m_eff = b.mi[c] * b.mj[c] / (b.mi[c] + b.mj[c]);
    const double a = std::sqrt(R_eff * overlap);
    const double fn_el = 4.0 / 3.0 * b.E_star[c] * a * overlap;  // = 4/3 E* √R* δ^{3/2}
    double xi[3] = {b.xix[c], b.xiy[c], b.xiz[c]}, ft[3], f_cap;
    const double fn = contact_normal_tangential<false>(b.E_star[c], b.G_star[c], b.beta[c], b.mu[c],
                                                       b.root_st_over_sn[c], a, fn_el, fn_el, m_eff, dt, nrm, v, xi, ft, f_cap);
    const double f[3] = {touching ? fn * nrm[0] + ft[0] : 0.0, touching ? fn * nrm[1] + ft[1] : 0.0,
                         touching ? fn * nrm[2] + ft[2] : 0.0};
    b.fx[c] = f[0];
    b.fy[c] = f[1];
    b.fz[c] = f[2];
    b.nfx[c] = nrm[1] * f[2] - nrm[2] * f[1];
    b.nfy[c] = nrm[2] * f[0] - nrm[0] * f[2];
    b.nfz[c] = nrm[0] * f[1] - nrm[1] * f[0];
    b.xix[c] = touching ? xi[0] : 0.0;
    b.xiy[c] = touching ? xi[1] : 0.0;
    b.xiz[c] = touching ? xi[2] : 0.0;
    b.fn[c] = touching ? f_cap : 0.0;
    b.li[c] = li;
    b.lj[c] = lj;
    b.nx[c] = nrm[0];
    b.ny[c] = nrm[1];
    b.nz[c] = nrm[2];
    b.touching[c] = touching ? 1.0 : 0.0;
  }
}

}  // namespace pb::dem
