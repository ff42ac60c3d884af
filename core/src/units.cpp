#include "pb/core/units.hpp"

#include <fmt/format.h>

#include "pb/core/error.hpp"

namespace pb {

double length_unit_to_metres(const std::string& unit, const std::string& what) {
  if (unit == "m") return 1.0;
  if (unit == "mm") return 1e-3;
  if (unit == "um" || unit == "µm") return 1e-6;
  throw Error(fmt::format("{}: unknown length unit '{}' (use m, mm or um)", what, unit));
}

}  // namespace pb
