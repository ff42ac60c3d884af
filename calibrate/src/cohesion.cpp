#include "pb/calibrate/cohesion.hpp"

#include <cmath>

namespace pb::calibrate {

double effective_radius(double r1, double r2) { return r1 * r2 / (r1 + r2); }  // eq. 3.9

double cohesion_number(double gamma, double E_star, double R_star, double density, double g) {
  return std::cbrt(std::pow(gamma, 5) / (E_star * E_star * std::pow(R_star, 8))) / (density * g);  // eq. 3.32
}

double scale_gamma_to_modulus(double gamma_exp, double E_star_exp, double E_star_sim) {
  return gamma_exp * std::pow(E_star_sim / E_star_exp, 0.4);  // eq. 5.1
}

double scale_gamma_to_radius(double gamma1, double R1_star, double R2_star) {
  return gamma1 * std::pow(R1_star / R2_star, 1.6);  // eq. 5.2
}

}  // namespace pb::calibrate
