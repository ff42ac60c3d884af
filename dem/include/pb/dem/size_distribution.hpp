#pragma once
/// A factory's particle size distribution, as a scale factor of its shape (a clump keeps its
/// shape; its mass scales with s³ and its inertia with s⁵). Sieve cuts are distributions by
/// mass; `by: mass` samples bodies so that the inserted mass follows the distribution.
#include <array>
#include <random>
#include <string>
#include <vector>

namespace pb {
class ConfigNode;
}

namespace pb::dem {

struct SizeDistribution {
  enum class Kind { fixed, uniform, normal, lognormal, table } kind = Kind::fixed;
  double mean = 1.0, std = 0.0;  ///< of the scale (normal, lognormal; fixed: mean)
  double min = 0.0, max = 0.0;   ///< truncation (uniform: the range); 0: none given
  /// table: (scale, cumulative fraction) points, both increasing, from 0 to 1
  std::vector<std::array<double, 2>> table;
  bool by_mass = false;          ///< the distribution is of mass, not of number

  bool is_fixed() const { return kind == Kind::fixed; }
  /// Smallest and largest scale a sample can have.
  double lowest() const;
  double highest() const;
  /// The distribution's own cumulative fraction (of number, or of mass with by_mass) below s.
  double cdf(double s) const;
  /// One body's scale. For by_mass, a draw s from the mass distribution is kept with
  /// probability (lowest/s)³, which makes the number density ∝ mass density / s³.
  double sample(std::mt19937_64& rng) const;
  /// Mean s³ per body (number-weighted), for the count a total mass holds.
  double mean_cube() const;
};

/// Reads `size: {distribution: fixed|uniform|normal|lognormal|table, mean, std, min, max,
/// table: [[s, F], …], by: number|mass}`; every inconsistency is an error naming the key.
SizeDistribution read_size_distribution(const ConfigNode& n);

/// "fixed", "uniform", … (for messages and outputs).
std::string to_string(SizeDistribution::Kind k);

}  // namespace pb::dem
