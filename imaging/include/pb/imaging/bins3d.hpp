#pragma once
/// `powderbench image bins3d`: the heap cut into nx×ny×nz bins (thesis §3.4.2); number and
/// mass fractions per bin, CoV overall and per depth layer, CoV_r (binomial and label
/// permutation), S_n, Lacey / Ashton / Poole indices and GMMI.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "pb/imaging/sphere_table.hpp"

namespace pb::imaging {

struct Bins3dOptions {
  std::array<int, 3> bins{10, 1, 10};           ///< nx, ny (depth), nz
  std::optional<Eigen::AlignedBox3d> region;    ///< default: bounding box of the particle centres
  int min_particles = 10;                       ///< bins with fewer particles are not used
  int draws = 100;
  std::uint64_t seed = 1;
};

/// Report with the JSON conventions of `image analyse`.
nlohmann::json analyse_bins3d(const ParticleSet& particles, const Bins3dOptions& options);

/// Writes `report` (analyse_bins3d's) to `json_path` and, beside it, <stem>.png: CoV and
/// CoV_r per depth layer and material (number basis), as bars. Both atomically.
void write_bins3d(const std::filesystem::path& json_path, const nlohmann::json& report);

/// "10x4x10" → {10, 4, 10}; throws naming the option.
std::array<int, 3> parse_bins3(const std::string& text, const std::string& what);

}  // namespace pb::imaging
