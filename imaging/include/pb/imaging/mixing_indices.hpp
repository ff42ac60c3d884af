#pragma once
/// Mixture-quality statistics of the study (thesis §2.1.5 and §3.4): concentration spread
/// and CoV, the random-mixture reference CoV_r, S_n, Lacey / Ashton / Poole indices, GMMI.
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

namespace pb::imaging {

/// Mean, population standard deviation and CoV of per-bin concentrations (Eqs. 3.34–3.36).
struct Spread {
  double mean = 0, std = 0, cov = 0;
};
Spread spread(const std::vector<double>& concentrations);

/// σ_R/P with σ_R = √(P(1−P)/N) (Eq. 3.37 over P): CoV of a random mixture of N particles per bin.
double analytic_random_cov(double p, double n);

/// CoV_r by Monte Carlo (§3.4.3): each draw gives every bin a random-mixture fraction —
/// Binomial(N_k, P)/N_k, the exact random mixture of its N_k particles (the study drew
/// normals of σ_R) — and takes the CoV over the bins; returns the mean over `draws`.
double random_mixture_cov(double p, const std::vector<double>& particles_per_bin, int draws, std::mt19937_64& rng);

/// Label-permutation reference: the particles keep their positions (bin) and weights, their
/// material labels are shuffled, the bins re-counted; mean CoV over `draws` of material
/// `material`'s weighted fraction. Bins with index < 0 are ignored.
double permutation_cov(const std::vector<int>& bin_of_particle, const std::vector<int>& material_of_particle,
                       const std::vector<double>& weight_of_particle, int bins, int material, int draws,
                       std::mt19937_64& rng);

/// Lacey (Eq. 2.9), Ashton–Valentin (Eq. 2.10) and Poole (Eq. 2.11) indices from the
/// concentration variance σ², the overall fraction P and the mean particles per bin N.
struct MixingIndices {
  double lacey = 0, ashton = 0, poole = 0;
};
MixingIndices mixing_indices(double variance, double p, double particles_per_bin);

/// Generalised mean mixing index (Asmar et al. 2002, Eqs. 2.13–2.14) of the particles with
/// `is_member` against all particles, per axis from `reference`; [3] is the mean of x, y, z.
std::array<double, 4> gmmi(const std::vector<Eigen::Vector3d>& positions, const std::vector<bool>& is_member,
                           const Eigen::Vector3d& reference);

}  // namespace pb::imaging
