#include "pb/core/parse_numbers.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "pb/core/error.hpp"

namespace pb {

std::optional<double> parse_finite(const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& what, std::size_t count) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto v = parse_finite(item);
    if (!v) throw Error(fmt::format("{}: '{}' is not a finite number", what, item));
    out.push_back(*v);
  }
  if (out.empty() || (count > 0 && out.size() != count))
    throw Error(fmt::format("{}: expected {} comma-separated numbers, got '{}'", what, count > 0 ? count : 1, text));
  return out;
}

}  // namespace pb
