#pragma once
/// Medial-axis sphere-clump generation: medial balls as candidates, greedy selection by
/// interior volume covered, NLopt refinement of centres/radii for IoU with the solid, then
/// exact volume and centre-of-mass matching.
#include <memory>
#include <vector>

#include "pb/shapegen/mass_properties.hpp"
#include "pb/shapegen/sphere.hpp"
#include "pb/shapegen/tri_mesh.hpp"

namespace pb::shapegen {

struct ClumpOptions {
  bool match_volume = true;      ///< scale radii / translate so volume and COM match the mesh
  bool refine = true;            ///< NLopt refinement (off: greedy medial balls only)
  int surface_samples = 8000;    ///< medial-axis samples
  int grid_cells = 64;           ///< optimisation grid, cells along the longest axis
  int quality_cells = 128;       ///< quality (IoU) grid, cells along the longest axis
  int max_evaluations = 300;     ///< NLopt evaluations per refinement
  int union_cells = 48;          ///< quadrature cells per sphere diameter for union props
  unsigned seed = 1;
  /// Throws pb::Error naming the first bad field.
  void check() const;
};

/// Agreement of the clump with the grain, all dimensionless (distances as fractions of d_v).
struct ClumpQuality {
  double iou = 0.0;
  double volume_ratio = 0.0;       ///< clump union volume / mesh volume
  double centroid_offset = 0.0;    ///< |c_clump - c_mesh| / d_v
  double surface_distance_mean = 0.0;
  double surface_distance_max = 0.0;
  double inertia_error = 0.0;      ///< max relative error of principal moments
};

struct Clump {
  std::vector<Sphere> spheres;     ///< in the mesh frame [m]
  MassProperties properties;       ///< union, mesh frame
  double sphere_volume_sum = 0.0;
  ClumpQuality quality;
  double seconds = 0.0;            ///< build time of this clump (excluding shared set-up)
};

/// Holds everything shared between clumps of one grain (mass properties, voxel grids,
/// medial candidates, greedy order), so sweeps over N pay the set-up once.
class ClumpBuilder {
 public:
  /// `mesh` must be validated and in metres.
  ClumpBuilder(const TriMesh& mesh, const ClumpOptions& options);
  ~ClumpBuilder();
  ClumpBuilder(const ClumpBuilder&) = delete;
  ClumpBuilder& operator=(const ClumpBuilder&) = delete;

  const MassProperties& mesh_properties() const;
  double equivalent_diameter() const;
  std::size_t candidate_count() const;
  double setup_seconds() const;

  /// Clump of exactly n spheres (n >= 1).
  Clump build(int n);
  /// Fewest spheres (<= max_n) whose IoU reaches `target`; the best found if none does.
  Clump build_for_iou(double target, int max_n);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pb::shapegen
