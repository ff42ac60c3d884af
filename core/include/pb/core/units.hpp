#pragma once
/// Length units at the edges of the program (STL files carry none). Inside: SI metres.
#include <string>

namespace pb {

/// Metres per unit for "m", "mm", "um" (also "µm"). Throws pb::Error for anything else,
/// naming `what` (e.g. "--units").
double length_unit_to_metres(const std::string& unit, const std::string& what = "units");

}  // namespace pb
