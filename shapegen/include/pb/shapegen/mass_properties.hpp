#pragma once
/// Mass properties of closed triangle meshes; the rigid-body types live in pb_core.
#include "pb/core/mass_properties.hpp"
#include "pb/shapegen/sphere.hpp"
#include "pb/shapegen/tri_mesh.hpp"

namespace pb::shapegen {

using pb::equivalent_diameter;
using pb::MassProperties;
using pb::principal_frame;
using pb::principal_moments;
using pb::PrincipalFrame;
using pb::sphere_union_mass_properties;
using pb::sphere_volume_sum;
using pb::to_frame;

/// Exact properties of a closed, outward-oriented triangle mesh by signed tetrahedra
/// (divergence theorem; Tonon 2004 covariance form).
MassProperties mesh_mass_properties(const TriMesh& mesh);

}  // namespace pb::shapegen
