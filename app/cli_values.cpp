#include "cli_values.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "pb/core/error.hpp"
#include "pb/core/parse_numbers.hpp"

namespace pb::app {
namespace {

/// parse_finite as an out-parameter, for the chained checks below.
bool to_number(const std::string& s, double& v) {
  const auto x = parse_finite(s);
  if (x) v = *x;
  return x.has_value();
}

}  // namespace

Eigen::AlignedBox3d parse_region_mm(const std::string& text, const std::string& what) {
  const auto v = parse_number_list(text, what, 6);
  const Eigen::Vector3d lo(v[0], v[1], v[2]), hi(v[3], v[4], v[5]);
  if (!(hi.array() > lo.array()).all())
    throw Error(fmt::format("{}: each max must exceed its min (xmin,ymin,zmin,xmax,ymax,zmax in mm)", what));
  return {lo * 1e-3, hi * 1e-3};
}

std::array<double, 2> parse_slab_mm(const std::string& text_in, const std::string& what) {
  std::string text = text_in;
  if (text.ends_with("mm")) text.resize(text.size() - 2);
  const auto colon = text.find(':');
  double a = 0, b = 0;
  if (colon == std::string::npos || !to_number(text.substr(0, colon), a) || !to_number(text.substr(colon + 1), b) ||
      a < 0 || b <= a)
    throw Error(fmt::format("{}: '{}' is not FROM:TO in mm from the viewed wall with 0 <= FROM < TO (e.g. 0:2mm)", what,
                            text_in));
  return {a * 1e-3, b * 1e-3};
}

std::vector<std::pair<std::string, double>> parse_named_values(const std::string& text, const std::string& what) {
  std::vector<std::pair<std::string, double>> out;
  double single = 0;
  if (to_number(text, single)) {
    if (!(single > 0)) throw Error(fmt::format("{}: {} must be positive", what, text));
    return {{"*", single}};
  }
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    double v = 0;
    if (eq == std::string::npos || eq == 0 || !to_number(item.substr(eq + 1), v) || !(v > 0))
      throw Error(fmt::format("{}: '{}' is not NAME=positive number", what, item));
    out.emplace_back(item.substr(0, eq), v);
  }
  if (out.empty()) throw Error(fmt::format("{}: no values given", what));
  return out;
}

}  // namespace pb::app
