#pragma once
/// The Cohesion number (thesis §3.1.5) and the surface-energy scalings that keep it constant
/// (§5.4.2–5.4.3). SI units.
#include "pb/dem/contact_law.hpp"

namespace pb::calibrate {

/// R* = R₁R₂/(R₁ + R₂) (thesis eq. 3.9).
double effective_radius(double r1, double r2);
/// E* of two materials: the contact law's (pb/dem/contact_law.hpp, eq. 3.11).
using dem::effective_modulus;

/// Coh = (1/(ρg)) (Γ⁵/(E*² R*⁸))^{1/3} (eq. 3.32).
double cohesion_number(double gamma, double E_star, double R_star, double density, double g = 9.81);

/// Γ at another modulus with Coh kept: Γ_sim = Γ_exp (E*_sim/E*_exp)^{2/5} (eq. 5.1).
double scale_gamma_to_modulus(double gamma_exp, double E_star_exp, double E_star_sim);

/// Γ at another R*, as the study writes it: Γ₂ = Γ₁ (R₁*/R₂*)^{8/5} (eq. 5.2).
double scale_gamma_to_radius(double gamma1, double R1_star, double R2_star);

}  // namespace pb::calibrate
