#pragma once
/// Lab geometry: the study's heap box (thesis §4.1: 200 mm high × 191 mm wide × 16 mm deep
/// Perspex, open at the top) and a plastic lab funnel above its centre. The study gives no
/// funnel dimensions; the defaults are a common 75 mm polypropylene funnel (60° cone,
/// 10 mm stem bore, 20 mm stem), outlet at the box's top edge — see docs/validation.md.
#include <Eigen/Core>

#include "pb/core/tri_mesh.hpp"

namespace pb::lab {

struct BoxSpec {
  double width = 0.191, depth = 0.016, height = 0.2;  ///< x, y, z [m]; the box spans [0, w] × [0, d] × [0, h]
};

struct FunnelSpec {
  double top_diameter = 0.075;     ///< cone mouth [m]
  double outlet_diameter = 0.010;  ///< stem bore [m]
  double half_angle_deg = 30;      ///< cone half-angle from the axis
  double stem_length = 0.020;      ///< [m]
  double outlet_height = 0.2;      ///< stem exit above the floor [m]
  Eigen::Vector2d axis{0.0955, 0.008};  ///< (x, y) of the funnel axis
  int segments = 48;

  double cone_height() const;      ///< vertical extent of the cone
  double top_z() const { return outlet_height + stem_length + cone_height(); }
  /// Inner radius of the funnel at height z (stem bore below the cone).
  double radius_at(double z) const;
};

/// The funnel's open surface: cone + cylindrical stem, as one triangle mesh.
TriMesh funnel_mesh(const FunnelSpec& f);

/// The open box: floor and four walls.
TriMesh open_box_mesh(const BoxSpec& b);

}  // namespace pb::lab
