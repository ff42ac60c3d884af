#pragma once
/// Sub-pixel classification: a pixel on a grain boundary is part one grain, part another (or
/// the background). Its colour is unmixed into the reference colours, c = Σ_j f_j e_j with
/// Σ_j f_j = 1, so that a bin's material areas add up as the blur and the sensor mixed them.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "pb/imaging/colour.hpp"

namespace pb::imaging {

struct Unmixed {
  std::vector<double> fraction;  ///< per reference colour, Σ = 1 (may dip slightly below 0)
  double delta_e = 0;            ///< CIE76 ΔE*ab between the pixel and its best non-negative mix
};

class Unmixer {
 public:
  /// `references`: the colours a pixel may be a mix of (materials and background), at most 16.
  /// Colours are mixed as (sRGB/255)^mix_gamma: 1 mixes the stored values, as JPEG coding,
  /// image libraries' blurs and rescaling do; 2.2 mixes (about) linear light, as a lens's blur
  /// does, and 2 suits a camera's photo best: blurred in linear light, then JPEG-coded
  /// (docs/imaging.md has the errors of each choice on both kinds of image).
  /// max_parts (1–3): how many references one pixel may mix; below 3 the fractions are
  /// always the clamped best fit (no sum-to-one solution over all references).
  explicit Unmixer(const std::vector<Rgb>& references, double mix_gamma = 1.0, int max_parts = 3);
  Unmixed unmix(Rgb pixel) const;

 private:
  Eigen::Vector3d to_space(Rgb c) const;
  std::array<double, 3> to_lab(const Eigen::Vector3d& v) const;

  double gamma_;
  std::vector<Eigen::Vector3d> ref_;        ///< in the mixing space
  std::vector<std::vector<int>> subsets_;   ///< candidate sets of ≤ 3 references, smallest first
  bool free_ = false;                       ///< ≤ 4 references: the sum-to-one solution is unique
  Eigen::MatrixXd free_solve_;              ///< (n−1)×3: c − e_last ↦ the first n−1 fractions
};

}  // namespace pb::imaging
