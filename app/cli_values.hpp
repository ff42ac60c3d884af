#pragma once
// Parsers for the small structured option values of the imaging commands. Each throws a
// pb::Error naming the option.
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <utility>
#include <vector>

namespace pb::app {

/// "xmin,ymin,zmin,xmax,ymax,zmax" in mm → a box in metres.
Eigen::AlignedBox3d parse_region_mm(const std::string& text, const std::string& what);

/// "a:b" or "a:bmm" in mm → {a, b} in metres, 0 ≤ a < b.
std::array<double, 2> parse_slab_mm(const std::string& text, const std::string& what);

/// "NAME=v,NAME=v" (or a single number, returned as {"*", v}) with positive finite values.
std::vector<std::pair<std::string, double>> parse_named_values(const std::string& text, const std::string& what);

}  // namespace pb::app
