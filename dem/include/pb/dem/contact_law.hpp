#pragma once
/// Contact kernels (EDEM-equivalent): Hertz–Mindlin no-slip with restitution damping,
/// Coulomb friction, constant directional rolling friction, and Hertz–Mindlin with JKR.
/// Pure functions: no allocation, logging or throwing. SI units throughout.
#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "pb/dem/materials.hpp"

namespace pb::dem {

inline constexpr double kSqrt5over6 = 0.91287092917527690;  // √(5/6)

/// β = ln e / √(ln²e + π²) (EDEM); e = 0 gives −1 (critical damping limit).
inline double damping_beta(double e) {
  if (e <= 0.0) return -1.0;
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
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

/// Contact radius a(δ) on the stable branch (a >= a_c), by Newton's method from the larger
/// of the Hertz radius and a_c. δ must be >= δ_c.
double jkr_contact_radius(double delta, double R_eff, double E_star, double gamma);

/// Per-contact memory carried between steps.
struct ContactHistory {
  Eigen::Vector3d xi = Eigen::Vector3d::Zero();  ///< tangential spring displacement [m]
  bool bonded = false;                           ///< JKR contact formed and not yet broken
};

/// Kinematics of one contact, seen from body i (the other is j or a wall).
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

/// One contact evaluation. `history` is updated in place (spring increment, projection
/// into the current contact plane, Coulomb reset, JKR bond state).
///  - normal: elastic Hertz (or JKR) + damping 2√(5/6) β √(S_n m*) v_n, S_n = 2E* a
///    (a = √(R*δ) for Hertz), no clipping of the tensile end of the damped force: this
///    reproduces the input restitution exactly, independent of impact speed;
///  - tangential: F_t = −S_t ξ + 2√(5/6) β √(S_t m*) v_t, S_t = 8G* a, capped at μ|F_n|
///    (μ times the repulsive Hertz part 4E*a³/3R* for JKR), with ξ reset to the cap.
inline ContactResult evaluate_contact(const PairLaw& law, const ContactKinematics& k, double dt,
                                      ContactHistory& history) {
  ContactResult out;
  double a, fn_el, f_rep;
  if (law.gamma > 0.0) {
    const double delta_c = jkr_break_overlap(k.R_eff, law.E_star, law.gamma);
    if (k.delta >= 0.0) history.bonded = true;
    if (!history.bonded || k.delta < delta_c) {
      history = ContactHistory{};
      return out;
    }
    a = jkr_contact_radius(k.delta, k.R_eff, law.E_star, law.gamma);
    fn_el = jkr_force(a, k.R_eff, law.E_star, law.gamma);
    f_rep = 4.0 * law.E_star * a * a * a / (3.0 * k.R_eff);
  } else {
    if (k.delta <= 0.0) {
      history = ContactHistory{};
      return out;
    }
    a = std::sqrt(k.R_eff * k.delta);
    fn_el = 4.0 / 3.0 * law.E_star * a * k.delta;  // = 4/3 E* √R* δ^{3/2}
    f_rep = fn_el;
  }
  out.active = true;
  const double vn = k.v_rel.dot(k.n);
  const double sn = 2.0 * law.E_star * a;
  const double sqrt_sn_m = std::sqrt(sn * k.m_eff);
  const double fn = fn_el + 2.0 * kSqrt5over6 * law.beta * sqrt_sn_m * vn;
  const Eigen::Vector3d vt = k.v_rel - vn * k.n;
  // Spring history: rotate into the current tangent plane keeping its length, then add.
  const double xi_len2 = history.xi.squaredNorm();
  if (xi_len2 > 0.0) {
    const double xn = history.xi.dot(k.n);
    history.xi -= xn * k.n;
    const double proj2 = xi_len2 - xn * xn;
    if (proj2 > 0.0) history.xi *= std::sqrt(xi_len2 / proj2);
  }
  history.xi += vt * dt;
  const double st = 8.0 * law.G_star * a;
  // √(S_t m*) = √(4G*/E*) √(S_n m*): one square root serves both dampers.
  Eigen::Vector3d ft = -st * history.xi + 2.0 * kSqrt5over6 * law.beta * law.root_st_over_sn * sqrt_sn_m * vt;
  const double cap = law.mu * std::abs(law.gamma > 0.0 ? f_rep : fn);
  const double ft_len = ft.norm();
  if (ft_len > cap) {
    ft *= cap / ft_len;
    history.xi = st > 0.0 ? Eigen::Vector3d(-ft / st) : Eigen::Vector3d::Zero();
  }
  out.force = fn * k.n + ft;
  out.fn_magnitude = std::abs(law.gamma > 0.0 ? f_rep : fn);
  return out;
}

/// Rolling friction torque on body i (EDEM constant directional model):
/// τ = −μ_r |F_n| R_i ω̂_i, R_i = distance of the contact point from i's centre; its
/// magnitude is limited to √max_magnitude2 (the engine passes (|L|/dt)² so that the torque
/// cannot reverse the spin within a step). One square root.
inline Eigen::Vector3d rolling_torque(double mu_r, double fn, double lever, const Eigen::Vector3d& omega,
                                      double max_magnitude2 = HUGE_VAL) {
  const double w2 = omega.squaredNorm();
  if (mu_r <= 0.0 || w2 == 0.0) return Eigen::Vector3d::Zero();
  double mag = mu_r * fn * lever;
  if (mag * mag > max_magnitude2) mag = std::sqrt(max_magnitude2);
  return (-mag / std::sqrt(w2)) * omega;
}

}  // namespace pb::dem
