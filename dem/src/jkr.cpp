#include <cmath>

#include "pb/dem/contact_law.hpp"

namespace pb::dem {

double jkr_contact_radius(double delta, double R_eff, double E_star, double gamma) {
  // Solve g(a) = a²/R* − c√a − δ = 0, c = √(4πγ/E*), on the branch where g increases:
  // a >= a_m with a_m^{3/2} = c R*/4 (the overlap minimum). EDEM's break point δ_c lies just
  // above that minimum, so every δ >= δ_c has exactly one root there.
  const double c = std::sqrt(4.0 * std::numbers::pi * gamma / E_star);
  const double a_m = std::pow(0.25 * c * R_eff, 2.0 / 3.0);
  // Start above the root (g convex on this branch: Newton from the right converges monotonically).
  double a = std::max(a_m, std::sqrt(R_eff * std::max(delta, 0.0))) + std::sqrt(R_eff * c * c) + a_m;
  for (int it = 0; it < 100; ++it) {
    const double g = a * a / R_eff - c * std::sqrt(a) - delta;
    const double dg = 2.0 * a / R_eff - 0.5 * c / std::sqrt(a);
    double next = a - g / dg;
    if (next < a_m) next = a_m;
    if (std::abs(next - a) <= 1e-15 * a) return next;
    a = next;
  }
  return a;
}

}  // namespace pb::dem
