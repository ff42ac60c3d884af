#pragma once
#include "pb/core/tri_mesh.hpp"

namespace pb::shapegen {
using pb::mesh_bounds;
using pb::scale_mesh;
using pb::surface_area;
using pb::TriMesh;
}  // namespace pb::shapegen
