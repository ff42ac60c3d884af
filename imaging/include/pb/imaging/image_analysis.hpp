#pragma once
/// `powderbench image analyse`: classification → bins → per-material concentration, CoV,
/// random-mixture CoV_r and S_n (thesis §3.4.1, §3.4.3) on any rendered or photographed image.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "pb/imaging/pixel_bins.hpp"
#include "pb/imaging/render.hpp"
#include "pb/imaging/sphere_table.hpp"

namespace pb::imaging {

struct ImageAnalysisOptions {
  ClassifyOptions classify;
  BinOptions bins;
  int draws = 100;
  std::uint64_t seed = 1;
  /// Exact particle counts per bin: the simulation's sphere table and the render's mapping.
  const SphereTable* spheres = nullptr;
  std::optional<ViewMapping> mapping;
  /// Photo estimate: particle diameter [mm] per material (N_ik ≈ pixels / projected area).
  std::vector<std::pair<std::string, double>> particle_mm;
};

struct ImageAnalysis {
  ClassMap map;
  PixelBinGrid grid;
  std::vector<double> particles_per_bin;  ///< per bin (NaN if unknown)
  nlohmann::json report;
};

ImageAnalysis analyse_image(const Image& image, const ImageAnalysisOptions& options);

/// Writes the report to `json_path` and, beside it, <stem>_bins.csv, <stem>_indexed.png and
/// <stem>_map_<MATERIAL>.png (per-bin concentration maps with a colour bar, in mm). All atomically.
void write_image_analysis(const std::filesystem::path& json_path, const ImageAnalysis& analysis,
                          const ImageAnalysisOptions& options);


}  // namespace pb::imaging
