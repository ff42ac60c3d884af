#pragma once
/// Medial-axis approximation by interior Voronoi poles (Amenta, Choi & Kolluri 2001, "The
/// power crust"): the Voronoi vertex of each surface sample farthest from it on the inner
/// side converges to the medial axis as the sampling densifies.
#include <vector>

#include "pb/shapegen/mesh_query.hpp"
#include "pb/shapegen/sphere.hpp"
#include "pb/shapegen/tri_mesh.hpp"

namespace pb::shapegen {

struct MedialOptions {
  int surface_samples = 8000;  ///< area-weighted random surface samples
  unsigned seed = 1;
};

/// Interior medial balls: centres at inner poles, radius = distance to the nearest surface
/// sample (inscribed up to the sampling density). Sorted by decreasing radius; duplicates removed.
std::vector<Sphere> medial_axis_balls(const TriMesh& mesh, const MeshQuery& query,
                                      const MedialOptions& options);

}  // namespace pb::shapegen
