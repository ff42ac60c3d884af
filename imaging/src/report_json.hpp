#pragma once
// JSON helpers shared by the imaging reports.
#include <cmath>
#include <nlohmann/json.hpp>

namespace pb::imaging::detail {

/// A finite number, or null (undefined statistics such as CoV of a zero mean).
inline nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace pb::imaging::detail
