#include "pb/dem/size_distribution.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pb/core/config_node.hpp"
#include "pb/core/error.hpp"

namespace pb::dem {
namespace {

double normal_cdf(double x, double mu, double sigma) { return 0.5 * std::erfc(-(x - mu) / (sigma * std::numbers::sqrt2)); }

/// Lognormal parameters (of ln s) for a scale with this mean and standard deviation.
std::array<double, 2> lognormal_parameters(double mean, double sd) {
  const double s2 = std::log1p(sd * sd / (mean * mean));
  return {std::log(mean) - 0.5 * s2, std::sqrt(s2)};
}

/// The untruncated CDF of the normal or lognormal.
double raw_cdf(const SizeDistribution& d, double s) {
  if (d.kind == SizeDistribution::Kind::normal) return normal_cdf(s, d.mean, d.std);
  const auto [mu, sigma] = lognormal_parameters(d.mean, d.std);
  return s <= 0 ? 0.0 : normal_cdf(std::log(s), mu, sigma);
}

}  // namespace

std::string to_string(SizeDistribution::Kind k) {
  switch (k) {
    case SizeDistribution::Kind::fixed: return "fixed";
    case SizeDistribution::Kind::uniform: return "uniform";
    case SizeDistribution::Kind::normal: return "normal";
    case SizeDistribution::Kind::lognormal: return "lognormal";
    case SizeDistribution::Kind::table: return "table";
  }
  return "?";
}

double SizeDistribution::lowest() const {
  switch (kind) {
    case Kind::fixed: return mean;
    case Kind::table: return table.front()[0];
    default: return min;
  }
}

double SizeDistribution::highest() const {
  switch (kind) {
    case Kind::fixed: return mean;
    case Kind::table: return table.back()[0];
    default: return max;
  }
}

double SizeDistribution::cdf(double s) const {
  if (s < lowest()) return 0.0;
  if (s >= highest()) return 1.0;
  switch (kind) {
    case Kind::fixed: return 1.0;
    case Kind::uniform: return (s - min) / (max - min);
    case Kind::table: {
      const auto hi = std::upper_bound(table.begin(), table.end(), s, [](double x, const auto& p) { return x < p[0]; });
      const auto lo = hi - 1;
      return (*lo)[1] + ((*hi)[1] - (*lo)[1]) * (s - (*lo)[0]) / ((*hi)[0] - (*lo)[0]);
    }
    default: {
      const double a = raw_cdf(*this, min), b = raw_cdf(*this, max);
      return (raw_cdf(*this, s) - a) / (b - a);
    }
  }
}

double SizeDistribution::sample(std::mt19937_64& rng) const {
  if (kind == Kind::fixed) return mean;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto draw = [&]() -> double {
    switch (kind) {
      case Kind::uniform: return min + (max - min) * u(rng);
      case Kind::table: {  // inverse of the piecewise-linear CDF
        const double f = u(rng);
        const auto hi = std::lower_bound(table.begin() + 1, table.end(), f, [](const auto& p, double x) { return p[1] < x; });
        const auto lo = hi - 1;
        if ((*hi)[1] <= (*lo)[1]) return (*hi)[0];
        return (*lo)[0] + ((*hi)[0] - (*lo)[0]) * (f - (*lo)[1]) / ((*hi)[1] - (*lo)[1]);
      }
      case Kind::normal: {
        std::normal_distribution<double> g(mean, std);
        for (;;)
          if (const double s = g(rng); s >= min && s <= max) return s;
      }
      default: {
        const auto [mu, sigma] = lognormal_parameters(mean, std);
        std::lognormal_distribution<double> g(mu, sigma);
        for (;;)
          if (const double s = g(rng); s >= min && s <= max) return s;
      }
    }
  };
  if (!by_mass) return draw();
  const double lo = lowest();
  for (;;)
    if (const double s = draw(); u(rng) * s * s * s <= lo * lo * lo) return s;
}

double SizeDistribution::mean_cube() const {
  if (kind == Kind::fixed) return mean * mean * mean;
  // Σ over a fine grid of the number density (from the CDF; by mass: the mass density / s³).
  constexpr int kSteps = 4000;
  const double lo = lowest(), hi = highest(), h = (hi - lo) / kSteps;
  double number = 0.0, cube = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    const double s = lo + (k + 0.5) * h, w = cdf(lo + (k + 1) * h) - cdf(lo + k * h);
    const double n = by_mass ? w / (s * s * s) : w;
    number += n;
    cube += n * s * s * s;
  }
  return cube / number;
}

SizeDistribution read_size_distribution(const ConfigNode& n) {
  n.allow({"distribution", "mean", "std", "min", "max", "table", "by"});
  SizeDistribution d;
  const std::string kind = n.text("distribution");
  if (kind == "fixed") d.kind = SizeDistribution::Kind::fixed;
  else if (kind == "uniform") d.kind = SizeDistribution::Kind::uniform;
  else if (kind == "normal") d.kind = SizeDistribution::Kind::normal;
  else if (kind == "lognormal") d.kind = SizeDistribution::Kind::lognormal;
  else if (kind == "table") d.kind = SizeDistribution::Kind::table;
  else n.fail("distribution", fmt::format("'{}' is not one of fixed, uniform, normal, lognormal, table", kind));
  const std::string by = n.text("by", "number");
  if (by != "number" && by != "mass") n.fail("by", fmt::format("'{}' is not number or mass", by));
  d.by_mass = by == "mass";
  using K = SizeDistribution::Kind;
  auto refuse = [&](std::initializer_list<const char*> keys) {
    for (const char* k : keys)
      if (n.has(k)) n.fail(k, fmt::format("is not used by a {} distribution", kind));
  };
  switch (d.kind) {
    case K::fixed:
      refuse({"std", "min", "max", "table"});
      d.mean = n.positive("mean", 1.0);
      break;
    case K::uniform:
      refuse({"mean", "std", "table"});
      d.min = n.positive("min");
      d.max = n.positive("max");
      if (!(d.max > d.min)) n.fail("max", "must be larger than min");
      break;
    case K::normal:
    case K::lognormal: {
      refuse({"table"});
      d.mean = n.positive("mean");
      d.std = n.positive("std");
      // Truncation: given, or ±3 standard deviations (normal: above 0).
      d.min = n.has("min") ? n.positive("min") : std::max(d.mean - 3 * d.std, d.kind == K::normal ? 0.01 * d.mean : 0.0);
      if (d.kind == K::lognormal && !n.has("min")) {
        const auto [mu, sigma] = lognormal_parameters(d.mean, d.std);
        d.min = std::exp(mu - 3 * sigma);
      }
      if (n.has("max")) d.max = n.positive("max");
      else if (d.kind == K::normal) d.max = d.mean + 3 * d.std;
      else {
        const auto [mu, sigma] = lognormal_parameters(d.mean, d.std);
        d.max = std::exp(mu + 3 * sigma);
      }
      if (!(d.max > d.min)) n.fail("max", "must be larger than min");
      // A window far out in a tail would make the truncated draw loop for ever.
      const double p = raw_cdf(d, d.max) - raw_cdf(d, d.min);
      if (!(p >= 1e-3))
        n.fail(fmt::format("min..max [{}, {}] holds only {:.2g} of the {} distribution (mean {}, std {})", d.min, d.max, p,
                           kind, d.mean, d.std));
      break;
    }
    case K::table: {
      refuse({"mean", "std", "min", "max"});
      const ConfigNode t = n.need("table");
      if (!t.is_list() || t.size() < 2) n.fail("table", "must list at least two [scale, cumulative fraction] points");
      for (const auto& row : t.items()) {
        if (!row.is_list() || row.size() != 2) n.fail("table", "each point must be [scale, cumulative fraction]");
        const auto v = row.items();
        d.table.push_back({v[0].as_number(), v[1].as_number()});
      }
      for (std::size_t k = 0; k < d.table.size(); ++k) {
        if (!(d.table[k][0] > 0)) n.fail("table", "scales must be positive");
        if (k > 0 && !(d.table[k][0] > d.table[k - 1][0])) n.fail("table", "scales must increase");
        if (k > 0 && d.table[k][1] < d.table[k - 1][1]) n.fail("table", "cumulative fractions must not decrease");
      }
      if (d.table.front()[1] != 0.0 || d.table.back()[1] != 1.0)
        n.fail("table", "the cumulative fraction must go from 0 (first point) to 1 (last point)");
      break;
    }
  }
  // by mass: a draw is kept with probability (lowest/s)³; a wide range would waste draws.
  if (d.by_mass && d.highest() / d.lowest() > 10)
    n.fail("by", fmt::format("by mass needs max/min ≤ 10 (here {:.3g}); narrow the range", d.highest() / d.lowest()));
  return d;
}

}  // namespace pb::dem
