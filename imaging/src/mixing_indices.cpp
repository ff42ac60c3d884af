#include "pb/imaging/mixing_indices.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace pb::imaging {

Spread spread(const std::vector<double>& c) {
  Spread s;
  if (c.empty()) return s;
  s.mean = std::accumulate(c.begin(), c.end(), 0.0) / c.size();  // Eq. 3.34
  double sq = 0;
  for (double v : c) sq += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(sq / c.size());                                 // Eq. 3.35 (population)
  s.cov = s.mean > 0 ? s.std / s.mean : std::numeric_limits<double>::quiet_NaN();  // Eq. 3.36
  return s;
}

double analytic_random_cov(double p, double n) { return std::sqrt(p * (1 - p) / n) / p; }  // Eq. 3.37 / P

double random_mixture_cov(double p, const std::vector<double>& particles_per_bin, int draws, std::mt19937_64& rng) {
  if (particles_per_bin.empty() || draws <= 0 || !(p > 0)) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> fractions(particles_per_bin.size());
  double total = 0;
  for (int d = 0; d < draws; ++d) {
    for (std::size_t k = 0; k < particles_per_bin.size(); ++k) {
      const double n = particles_per_bin[k];
      const auto whole = static_cast<long>(std::llround(std::max(1.0, n)));
      std::binomial_distribution<long> draw(whole, std::clamp(p, 0.0, 1.0));
      fractions[k] = static_cast<double>(draw(rng)) / whole;
    }
    total += spread(fractions).cov;
  }
  return total / draws;
}

double permutation_cov(const std::vector<int>& bin_of_particle, const std::vector<int>& material_of_particle,
                       const std::vector<double>& weight_of_particle, int bins, int material, int draws,
                       std::mt19937_64& rng) {
  std::vector<int> order(material_of_particle.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> member(bins), all(bins);
  double total = 0;
  int counted = 0;
  for (int d = 0; d < draws; ++d) {
    std::shuffle(order.begin(), order.end(), rng);  // particle i takes the identity of particle order[i]
    std::fill(member.begin(), member.end(), 0.0);
    std::fill(all.begin(), all.end(), 0.0);
    for (std::size_t i = 0; i < order.size(); ++i) {
      const int b = bin_of_particle[i];
      if (b < 0) continue;
      const int j = order[i];
      all[b] += weight_of_particle[j];
      if (material_of_particle[j] == material) member[b] += weight_of_particle[j];
    }
    std::vector<double> c;
    for (int b = 0; b < bins; ++b)
      if (all[b] > 0) c.push_back(member[b] / all[b]);
    const double cov = spread(c).cov;
    if (std::isfinite(cov)) total += cov, ++counted;
  }
  return counted ? total / counted : std::numeric_limits<double>::quiet_NaN();
}

MixingIndices mixing_indices(double variance, double p, double n) {
  MixingIndices m;
  const double s0 = p * (1 - p);       // Eq. 2.4: fully segregated
  const double sr = p * (1 - p) / n;   // Eq. 2.5: random
  m.lacey = (s0 - variance) / (s0 - sr);                                             // Eq. 2.9
  m.ashton = variance > 0 ? std::sqrt(std::max(0.0, (std::log(s0) - std::log(variance)) / (std::log(s0) - std::log(sr))))
                          : std::numeric_limits<double>::infinity();                 // Eq. 2.10
  m.poole = std::sqrt(variance) / std::sqrt(sr);                                     // Eq. 2.11
  return m;
}

std::array<double, 4> gmmi(const std::vector<Eigen::Vector3d>& positions, const std::vector<bool>& is_member,
                           const Eigen::Vector3d& reference) {
  Eigen::Vector3d sum_member = Eigen::Vector3d::Zero(), sum_all = Eigen::Vector3d::Zero();
  long n = 0;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    sum_all += positions[k] - reference;
    if (is_member[k]) sum_member += positions[k] - reference, ++n;
  }
  std::array<double, 4> g{};
  if (n == 0 || positions.empty()) {
    g.fill(std::numeric_limits<double>::quiet_NaN());
    return g;
  }
  for (int a = 0; a < 3; ++a) g[a] = (sum_member[a] / n) / (sum_all[a] / positions.size());  // Eq. 2.14
  g[3] = (g[0] + g[1] + g[2]) / 3;                                                          // Eq. 2.13
  return g;
}

}  // namespace pb::imaging
