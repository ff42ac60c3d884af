#pragma once
// Area-weighted random points on a triangle mesh, with the outward face normal of each.
#include <Eigen/Core>
#include <vector>

#include "pb/shapegen/tri_mesh.hpp"

namespace pb::shapegen {

struct SurfaceSample {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;
};

/// Area-weighted random points on the faces.
std::vector<SurfaceSample> sample_surface(const TriMesh& mesh, int count, unsigned seed);

/// Up to `count` mesh vertices, drawn without replacement with probability proportional to
/// their share of the surface area (Efraimidis–Spirakis keys), with area-weighted normals.
/// Vertices lie on the scanned surface itself, unlike points on the flat facets, which keeps
/// Voronoi poles stable where the surface is nearly spherical.
std::vector<SurfaceSample> sample_vertices(const TriMesh& mesh, int count, unsigned seed);

}  // namespace pb::shapegen
