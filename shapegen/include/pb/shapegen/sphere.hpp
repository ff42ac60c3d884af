#pragma once
#include "pb/core/sphere.hpp"

namespace pb::shapegen {
using pb::Sphere;
}  // namespace pb::shapegen
