#pragma once
/// Contact kernels (EDEM-equivalent): Hertz–Mindlin no-slip with restitution damping,
/// Coulomb friction, constant directional rolling friction, and Hertz–Mindlin with JKR.
/// Pure functions: no allocation, logging or throwing. SI units throughout.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "pb/dem/material.hpp"

namespace pb::dem {

inline constexpr double kSqrt5over6 = 0.91287092917527690;  // √(5/6)

/// β = ln e / √(ln²e + π²) (EDEM); e = 0 gives −1 (critical damping limit).
inline double damping_beta(double e) {
  if (e <= 0.0) return -1.0;
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

/// Constants of one material pair, computed once (thesis eq. 3.11, 3.19; EDEM HM no-slip).
struct PairLaw {
  double E_star = 0.0;  ///< 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂
  double G_star = 0.0;  ///< 1/G* = 2(2−ν₁)(1+ν₁)/E₁ + 2(2−ν₂)(1+ν₂)/E₂
  double beta = 0.0;    ///< ln e / √(ln²e + π²)  (−1 for e = 0, 0 for e = 1)
  double mu = 0.0;
  double mu_r = 0.0;
  double gamma = 0.0;
  double root_st_over_sn = 0.0;  ///< √(S_t/S_n) = √(4G*/E*), for the tangential damper
};

/// Effective modulus of a contact, 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂ (thesis eq. 3.11).
inline double effective_modulus(double E1, double nu1, double E2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / E1 + (1 - nu2 * nu2) / E2);
}

/// The pair law from two materials and their interaction (thesis eq. 3.11, 3.19).
inline PairLaw make_pair_law(const Material& a, const Material& b, const Interaction& in) {
  PairLaw p;
  const double Ea = a.youngs_modulus(), Eb = b.youngs_modulus();
  p.E_star = effective_modulus(Ea, a.poisson, Eb, b.poisson);
  p.G_star = 1.0 / (2 * (2 - a.poisson) * (1 + a.poisson) / Ea + 2 * (2 - b.poisson) * (1 + b.poisson) / Eb);
  p.beta = damping_beta(in.restitution);
  p.mu = in.friction;
  p.mu_r = in.rolling_friction;
  p.gamma = in.surface_energy;
  p.root_st_over_sn = std::sqrt(4.0 * p.G_star / p.E_star);
  return p;
}

/// Hertz elastic normal force, thesis eq. 3.14: F = 4/3 E* √R* δ^{3/2}.
inline double hertz_force(double E_star, double R_eff, double delta) {
  return 4.0 / 3.0 * E_star * std::sqrt(R_eff) * delta * std::sqrt(delta);
}

/// Contact time of an elastic Hertz impact at approach speed v (Johnson 1985):
/// t = 2.87 (m*² / (R* E*² v))^{1/5}.
inline double hertz_contact_time(double m_eff, double R_eff, double E_star, double v) {
  return 2.87 * std::pow(m_eff * m_eff / (R_eff * E_star * E_star * v), 0.2);
}

/// JKR: force at contact radius a (thesis eq. 3.23):
/// F = 4E*a³/(3R*) − 4√(πγE*) a^{3/2}.
inline double jkr_force(double a, double R_eff, double E_star, double gamma) {
  return 4.0 * E_star * a * a * a / (3.0 * R_eff) - 4.0 * std::sqrt(std::numbers::pi * gamma * E_star) * a * std::sqrt(a);
}

/// JKR overlap at contact radius a (EDEM form): δ = a²/R* − √(4πγa/E*).
inline double jkr_overlap(double a, double R_eff, double E_star, double gamma) {
  return a * a / R_eff - std::sqrt(4.0 * std::numbers::pi * gamma * a / E_star);
}

/// Contact radius where an EDEM JKR contact breaks:
/// a_c = [9πγR*²/(2E*) (3/4 − 1/√2)]^{1/3}; the overlap there, δ_c = jkr_overlap(a_c) < 0.
inline double jkr_break_radius(double R_eff, double E_star, double gamma) {
  return std::cbrt(9.0 * std::numbers::pi * gamma * R_eff * R_eff / (2.0 * E_star) * (0.75 - 1.0 / std::sqrt(2.0)));
}
inline double jkr_break_overlap(double R_eff, double E_star, double gamma) {
  return jkr_overlap(jkr_break_radius(R_eff, E_star, gamma), R_eff, E_star, gamma);
}

/// √a of a JKR contact: the largest root of h(s) = s⁴ − cR* s − δR* (δ = a²/R* − c√a,
/// c = √(4πγ/E*)), by Newton's method from `start` (0: cold). h is convex for s > 0, so from
/// any point right of the root the steps fall to it monotonically, and from a point left of
/// it but right of h's minimum (h'(s) > 0) the first step lands right of it. A cold start is
/// s₀ = k + (δ⁺R*)^{1/4}, k = (cR*)^{1/3}: h(s₀) >= 0 (in u = s/k, h/k⁴ = u⁴ − u − D with
/// D = δR*/k⁴). A warm start (the last step's root) needs two or three steps.
inline double jkr_root(double dR, double cR, double start) {
  double s = start;
  if (!(4.0 * s * s * s > cR)) s = std::cbrt(cR) + std::sqrt(std::sqrt(std::max(dR, 0.0)));
  for (int it = 0; it < 60; ++it) {
    const double s3 = s * s * s;
    const double step = (s3 * s - cR * s - dR) / (4.0 * s3 - cR);
    s -= step;
    if (!(std::abs(step) > 1e-15 * s)) break;
  }
  return s;
}

/// c = √(4πγ/E*), and cR*: the JKR term of h(s) above.
inline double jkr_c(double E_star, double gamma) { return std::sqrt(4.0 * std::numbers::pi * gamma / E_star); }
inline double jkr_cR(double R_eff, double E_star, double gamma) { return jkr_c(E_star, gamma) * R_eff; }

/// Contact radius a(δ) on the stable branch (a >= a_c), from a cold start. δ must be >= δ_c.
inline double jkr_contact_radius(double delta, double R_eff, double E_star, double gamma) {
  const double s = jkr_root(delta * R_eff, jkr_cR(R_eff, E_star, gamma), 0.0);
  return s * s;
}

/// The break point in the universal form D_c = δ_c R*/k⁴ (k = (cR*)^{1/3}): with
/// a_c = u_c² k² with u_c⁶ = 9/8 (3/4 − 1/√2) by jkr_break_radius(), D_c = u_c⁴ − u_c ≈ −0.4708.
inline const double kJkrBreakD = [] {
  const double u = std::pow(9.0 / 8.0 * (0.75 - 1.0 / std::sqrt(2.0)), 1.0 / 6.0);
  return u * u * u * u - u;
}();

/// Whether δ is below the break point δ_c, without a cube root: δR* < D_c k⁴ ⟺
/// (δR*)³ < D_c³ (cR*)⁴.
inline bool jkr_broken(double dR, double cR) {
  const double cR2 = cR * cR;
  return dR * dR * dR < kJkrBreakD * kJkrBreakD * kJkrBreakD * (cR2 * cR2);
}

/// Whether a contact at overlap δ (negative: gap) is apart: a JKR bond forms at δ >= 0 (a
/// sphere placed exactly touching sticks), a Hertz contact needs δ > 0.
inline bool contact_apart(double delta, const PairLaw& law) { return law.gamma > 0.0 ? delta < 0.0 : delta <= 0.0; }

/// Per-contact memory carried between steps.
struct ContactHistory {
  Eigen::Vector3d xi = Eigen::Vector3d::Zero();  ///< tangential spring displacement [m]
  bool bonded = false;                           ///< JKR contact formed and not yet broken
  std::uint8_t padding[3] = {0, 0, 0};           ///< named, so that a checkpoint's bytes are all state
  float jkr_root = 0.0f;                         ///< JKR: √a of the last step, the next solve's start
  float fn_step = 0.0f;           ///< sub-stepped normal motion: its mean normal force over the last step [N]
  std::int32_t sub_steps_left = 0;  ///< passes it is still sub-stepped (−1: no longer)
};

/// A Hertz contact's normal motion over the coming step as a two-body problem: the overlap
/// δ'' = −F_n(δ, δ')/m* + g, F_n = 4/3 E*√R* δ^{3/2} − 2√(5/6) β √(S_n m*) δ' (thesis eq.
/// 3.14–3.16, S_n = 2E*√(R*δ); no force for δ <= 0), g the pair's other accelerations along
/// the normal, integrated from (δ₀, δ'₀) over T in kSteps velocity-Verlet steps (a
/// compile-time count, so that a vectorised loop over contacts stays straight-line code).
/// kOnset: δ₀ = 0, the contact's first step taken back to where it began; the damper then
/// grows as t^{1/4}, and the steps grow as 2k + 1 (short first), else they are even.
/// Returns the velocity change of δ' the contact causes (J, > 0 pushes apart) and its
/// position effect ∫₀ᵀ J(t) dt (P). The engine applies m*J as the step's normal impulse and
/// m*P as the displacement beyond it: with ~13 steps per contact (20 % of the Rayleigh time)
/// one evaluation per step is off the input restitution by up to 10 % for e = 0.1,
/// depending on where in a step the contact starts; 8 steps at the onset and 4 after keep
/// it within 0.5 % (docs/dem.md).
struct NormalMotion {
  double J = 0.0, P = 0.0;
};
template <int kSteps, bool kOnset>
[[gnu::always_inline]] inline NormalMotion substep_normal(double E_star, double beta, double R_eff, double m_eff,
                                                          double delta, double rate, double g, double T) {
  // F/m* = k_el δ^{3/2} + k_d δ^{1/4} δ', with k_d = −2√(5/6) β √(2E* m*) R*^{1/4} / m*.
  const double inv_m = 1.0 / m_eff;
  const double k_el = 4.0 / 3.0 * E_star * std::sqrt(R_eff) * inv_m;
  const double k_d = -2.0 * kSqrt5over6 * beta * std::sqrt(2.0 * E_star * m_eff * std::sqrt(R_eff)) * inv_m;
  auto accel = [&](double d, double u) {  // F_n/m*, 0 when apart
    const double dp = d > 0.0 ? d : 0.0;
    const double s = std::sqrt(dp);
    return k_el * dp * s + k_d * std::sqrt(s) * u;
  };
  double d = delta, u = rate, J = 0.0, P = 0.0;
  double fa = accel(d, u);
#pragma GCC unroll 8
  for (int k = 0; k < kSteps; ++k) {
    const double h = kOnset ? T * (2 * k + 1) / (kSteps * kSteps) : T / kSteps;
    const double d1 = d + h * u + 0.5 * h * h * (g - fa);
    const double fb = accel(d1, u + h * (g - fa));
    P += h * J + 0.5 * h * h * fa;
    J += 0.5 * h * (fa + fb);
    u += h * (g - 0.5 * (fa + fb));
    d = d1;
    fa = fb;
  }
  return {J, P};
}

/// The normal state of a JKR contact at overlap δ: touching while bonded (the bond forms at
/// δ >= 0) and not broken (δ >= δ_c); the root s = √a after three Newton steps from `start`
/// (the last step's root, or for a new bond the full solve: the root moves little in a
/// step, so three keep it converged), the contact radius a = s², the elastic force (thesis eq. 3.23,
/// 4√(πγE*) = 2E*c) and its repulsive part 4E*a³/3R* (the friction cap). Branch-free: the
/// batch kernel's lanes run it; the caller clears the history when not touching.
struct JkrNormal {
  bool touching = false;
  double a = 0.0, fn_el = 0.0, f_rep = 0.0, root = 0.0;
};
[[gnu::always_inline]] inline JkrNormal jkr_steps(double delta, double R_eff, double E_star, double gamma, bool bonded,
                                                  double start) {
  const double c = jkr_c(E_star, gamma), cR = c * R_eff, dR = delta * R_eff;
  // Three steps written out, and the state below in arithmetic: no loop or branch in a lane.
  double s = start, s3 = s * s * s;
  s -= (s3 * s - cR * s - dR) / (4.0 * s3 - cR);
  s3 = s * s * s;
  s -= (s3 * s - cR * s - dR) / (4.0 * s3 - cR);
  s3 = s * s * s;
  s -= (s3 * s - cR * s - dR) / (4.0 * s3 - cR);
  s3 = s * s * s;
  const double f_rep = 4.0 * E_star * (s3 * s3) / (3.0 * R_eff);
  const double held = (bonded ? 1.0 : 0.0) + (delta >= 0.0 ? 1.0 : 0.0), intact = jkr_broken(dR, cR) ? 0.0 : 1.0;
  const bool touching = held * intact > 0.0;
  return {touching, s * s, f_rep - 2.0 * E_star * c * s3, f_rep, s};
}

/// Where a contact's solve starts: the last root of a bonded contact, else the full solve
/// from a cold start (a new bond; its overlap is needed only then).
template <class Overlap>
double jkr_start(const ContactHistory& h, double R_eff, double E_star, double gamma, Overlap&& overlap) {
  if (h.bonded && h.jkr_root > 0.0f) return h.jkr_root;
  return jkr_root(overlap() * R_eff, jkr_cR(R_eff, E_star, gamma), 0.0);
}

/// The history after a step: bonded with the new root while touching, cleared otherwise
/// (ξ is the tangential law's).
inline void jkr_keep(ContactHistory& h, bool touching, double root) {
  if (!touching) {
    h = ContactHistory{};
    return;
  }
  h.bonded = true;
  h.jkr_root = root > 0.0 && root < 1e30 ? static_cast<float>(root) : 0.0f;  // else the next step starts cold
}

struct ContactKinematics {
  Eigen::Vector3d n;      ///< unit normal, from j towards i
  double delta;           ///< overlap [m] (negative: gap)
  double R_eff;           ///< R*
  double m_eff;           ///< m*
  Eigen::Vector3d v_rel;  ///< velocity of i's contact point minus j's
};

struct ContactResult {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< on i (j gets −force)
  double fn_magnitude = 0.0;                        ///< |normal force| for rolling friction
  bool active = false;
};

/// The part of a contact common to Hertz and JKR once the contact radius a and the elastic
/// normal force F_el are known:
///  - normal: F_n = F_el + 2√(5/6) β √(S_n m*) v_n, S_n = 2E* a, no clipping of the tensile
///    end of the damped force: this reproduces the input restitution exactly, independent
///    of impact speed;
///  - tangential: the spring ξ is rotated into the current contact plane keeping its length,
///    then ξ += v_t dt; F_t = −S_t ξ + 2√(5/6) β √(S_t m*) v_t, S_t = 8G* a, capped at μ F_cap
///    (F_cap = |F_n|, or for JKR the repulsive part f_rep = 4E*a³/3R*), with ξ reset to the cap.
/// Plain doubles and selects instead of branches, so that the engine's batch loop vectorises
/// it; evaluate_contact() uses the same code for single contacts. Returns F_n (signed along
/// n); writes F_t, ξ and F_cap (the |F_n| rolling friction uses).
/// The law's constants come as scalars (E*, G*, β, μ, √(S_t/S_n)).
template <bool kJkr>
[[gnu::always_inline]] inline double contact_normal_tangential(double E_star, double G_star, double beta, double mu,
                                                              double root_st_over_sn, double a, double fn_el,
                                                              double f_rep, double m_eff, double dt, const double n[3],
                                                              const double v[3], double xi[3], double ft[3],
                                                              double& f_cap) {
  const double vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
  const double sn = 2.0 * E_star * a;
  const double sqrt_sn_m = std::sqrt(sn * m_eff);
  const double fn = fn_el + 2.0 * kSqrt5over6 * beta * sqrt_sn_m * vn;
  const double vt[3] = {v[0] - vn * n[0], v[1] - vn * n[1], v[2] - vn * n[2]};
  // Spring history: rotate into the current tangent plane keeping its length, then add.
  const double xi_len2 = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
  const double xn = xi[0] * n[0] + xi[1] * n[1] + xi[2] * n[2];
  const double proj2 = xi_len2 - xn * xn;
  const double keep = std::sqrt(proj2 > 0.0 ? xi_len2 / proj2 : 1.0);
  const double st = 8.0 * G_star * a;
  const double inv_st = st > 0.0 ? 1.0 / st : 0.0;
  // √(S_t m*) = √(4G*/E*) √(S_n m*): one square root serves both dampers.
  const double ct = 2.0 * kSqrt5over6 * beta * root_st_over_sn * sqrt_sn_m;
  double ft2 = 0.0;
  for (int d = 0; d < 3; ++d) {
    xi[d] = (xi[d] - xn * n[d]) * keep + vt[d] * dt;
    ft[d] = -st * xi[d] + ct * vt[d];
    ft2 += ft[d] * ft[d];
  }
  f_cap = kJkr && f_rep >= 0.0 ? f_rep : std::abs(fn);  // kJkr lanes with f_rep < 0 are Hertz (batches)
  const double cap = mu * f_cap;
  const bool slide = ft2 > cap * cap;
  const double scale = slide ? cap / std::sqrt(ft2) : 1.0;
  for (int d = 0; d < 3; ++d) {
    ft[d] *= scale;
    xi[d] = slide ? -ft[d] * inv_st : xi[d];
  }
  return fn;
}

/// One contact evaluation. `history` is updated in place (spring increment, projection
/// into the current contact plane, Coulomb reset, JKR bond state); the law is that of
/// contact_normal_tangential() on Hertz (a = √(R*δ), F_el = 4/3 E* √R* δ^{3/2}) or JKR.
[[gnu::always_inline]] inline ContactResult evaluate_contact(const PairLaw& law, const ContactKinematics& k,
                                                            double dt, ContactHistory& history) {
  ContactResult out;
  const double n[3] = {k.n.x(), k.n.y(), k.n.z()}, v[3] = {k.v_rel.x(), k.v_rel.y(), k.v_rel.z()};
  double ft[3], fn;
  if (law.gamma > 0.0) {
    if (!history.bonded && k.delta < 0.0) {  // apart
      history = ContactHistory{};
      return out;
    }
    const double start = jkr_start(history, k.R_eff, law.E_star, law.gamma, [&] { return k.delta; });
    const JkrNormal j = jkr_steps(k.delta, k.R_eff, law.E_star, law.gamma, history.bonded, start);
    jkr_keep(history, j.touching, j.root);
    if (!j.touching) return out;
    fn = contact_normal_tangential<true>(law.E_star, law.G_star, law.beta, law.mu, law.root_st_over_sn, j.a, j.fn_el,
                                         j.f_rep, k.m_eff, dt, n, v, history.xi.data(), ft, out.fn_magnitude);
  } else {
    if (k.delta <= 0.0) {
      history = ContactHistory{};
      return out;
    }
    const double a = std::sqrt(k.R_eff * k.delta);
    const double fn_el = 4.0 / 3.0 * law.E_star * a * k.delta;  // = 4/3 E* √R* δ^{3/2}
    fn = contact_normal_tangential<false>(law.E_star, law.G_star, law.beta, law.mu, law.root_st_over_sn, a, fn_el,
                                          fn_el, k.m_eff, dt, n, v, history.xi.data(), ft, out.fn_magnitude);
  }
  out.active = true;
  out.force = fn * k.n + Eigen::Vector3d(ft[0], ft[1], ft[2]);
  return out;
}

/// Rolling friction torque on body i (EDEM constant directional model):
/// τ = −μ_r |F_n| R_i ω̂_i, R_i = distance of the contact point from i's centre, ω̂_i = ω_i/|ω_i|
/// (zero when not spinning: spin_direction). The magnitude is limited to max_magnitude (the
/// engine passes |L|/dt, so the torque cannot reverse the spin within a step).
/// rolling_torque_magnitude: min(μ_r |F_n| R_i, max_magnitude), a select, so that the batch
/// kernel vectorises it; rolling_torque: the torque vector for a given ω̂.
[[gnu::always_inline]] inline double rolling_torque_magnitude(double mu_r, double fn, double lever,
                                                             double max_magnitude) {
  const double mag = mu_r * fn * lever;
  return mag > max_magnitude ? max_magnitude : mag;
}
[[gnu::always_inline]] inline Eigen::Vector3d rolling_torque(double mu_r, double fn, double lever,
                                                            const Eigen::Vector3d& omega_hat,
                                                            double max_magnitude = HUGE_VAL) {
  return -rolling_torque_magnitude(mu_r, fn, lever, max_magnitude) * omega_hat;
}

/// 1/|ω| (0 for ω = 0): ω̂ = ω · inverse_spin_rate(|ω|²), one division per body.
inline double inverse_spin_rate(double w2) { return w2 > 0.0 ? 1.0 / std::sqrt(w2) : 0.0; }

/// ω/|ω|, zero for ω = 0.
inline Eigen::Vector3d spin_direction(const Eigen::Vector3d& omega) {
  return omega * inverse_spin_rate(omega.squaredNorm());
}

}  // namespace pb::dem
