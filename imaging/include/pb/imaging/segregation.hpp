#pragma once
/// The study's segregation analysis of a heap in one call (thesis §3.4, Fig. 5.11–5.12, 6.7):
/// (a) the front view — the ID render of the front wall as the camera sees it, then the same
/// pixel bins as a photo; (b) layers across the depth in 3D bins (front, middle, every layer);
/// (c) the whole heap in 3D bins; and, if given, the experiment's photo with the same bins.
/// Per material: mean, CoV, CoV_r, S_n (number and mass for the 3D bins), dropped bins and why.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "pb/imaging/image_analysis.hpp"
#include "pb/imaging/render.hpp"
#include "pb/imaging/sphere_table.hpp"

namespace pb::imaging {

/// The experiment's photo of the front wall, analysed with the render's bins.
struct SegregationPhoto {
  std::filesystem::path file;
  double px_per_mm = 0;
  ClassifyOptions classify;  ///< its reference colours (default: the render's), ROI, method
};

struct SegregationOptions {
  /// The analysed volume [m]: the box interior from the floor to the heap's top. The front
  /// wall is its y_min face.
  Eigen::AlignedBox3d region;
  std::vector<PaletteEntry> colours;  ///< render colours per material (others get defaults)
  // (a) front view
  bool front_view = true;
  double px_per_mm = 10;
  BinOptions bins;                ///< bin_mm or grid, min_fill (px_per_mm is set from above)
  double slab = 0.002;            ///< [m] depth behind the wall whose particles N per bin counts
                                  ///< (the render draws every sphere: gaps show those behind)
  // (b) layers across the depth, (c) the whole heap
  double layer_thickness = 0.002;         ///< [m]; the depth is cut into round(depth/thickness) layers
  std::array<int, 2> layer_bins{10, 5};   ///< bins per layer along x and z
  std::array<int, 3> whole_bins{7, 1, 3}; ///< the study's 21 bins (Fig. 6.7)
  int min_particles = 10;                 ///< 3D bins with fewer are not used
  int draws = 100;
  std::uint64_t seed = 1;
  std::optional<SegregationPhoto> photo;
};

struct SegregationResult {
  nlohmann::json report;                      ///< the summary, as segregation.json holds it
  std::optional<RenderResult> front;          ///< the ID render
  RenderOptions front_render;                 ///< how it was rendered
  std::optional<ImageAnalysis> front_analysis, photo_analysis;
  ImageAnalysisOptions front_options, photo_options;
  nlohmann::json layers, whole;               ///< the full analyse_bins3d reports
};

/// Throws pb::Error (naming the part) if a part cannot be analysed, e.g. no bin reaches its
/// least fill or particle count.
SegregationResult analyse_segregation(const SphereTable& spheres, const ParticleSet& particles,
                                      const SegregationOptions& options);

/// Into `dir`: segregation.json, front_id.png (+ .render.json), front.json with its bins CSV
/// and concentration maps, layers.json/.png, whole.json/.png, photo.json and its maps. Atomic.
void write_segregation(const std::filesystem::path& dir, const SegregationResult& result);

}  // namespace pb::imaging
