#pragma once
/// Bulk density and solid fraction in a measurement region (an axis-aligned box or a
/// vertical cylinder), counting each element sphere by the fraction of its volume inside.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pb/core/sphere.hpp"

namespace pb::lab {

struct Region {
  enum class Kind { box, cylinder } kind = Kind::box;
  Eigen::AlignedBox3d box;          ///< box
  Eigen::Vector2d axis{0, 0};       ///< cylinder: axis (x, y), vertical
  double radius = 0, z0 = 0, z1 = 0;
  bool contains(const Eigen::Vector3d& p) const;
  double volume() const;
};

/// Fraction of the sphere's volume inside the region: exact 0 or 1 when the sphere is
/// clear of the boundary, otherwise by a 20³-point lattice over the ball (error ≈ 0.5 %
/// per cut sphere, unbiased over many).
double fraction_inside(const Sphere& s, const Region& r);

struct Packing {
  double mass = 0;            ///< [kg] inside the region
  double solid_volume = 0;    ///< [m³] inside the region
  double region_volume = 0;   ///< [m³]
  double bulk_density = 0;    ///< mass / region volume [kg/m³]
  double solid_fraction = 0;  ///< solid volume / region volume
};

/// `mass[i]`, `solid_volume[i]`: element sphere i's share of its body's mass and volume
/// (for clumps, the body's values split by element volume, so overlaps are not counted twice).
Packing measure_packing(const std::vector<Sphere>& spheres, const std::vector<double>& mass,
                        const std::vector<double>& solid_volume, const Region& region);

/// Mean height of a bed's top surface (max z + r) over square columns of width `column`
/// whose centres lie within `radius` of the z axis.
double fill_height(const std::vector<Sphere>& spheres, double radius, double column);

/// The core of a bed of height h in a vertical cylinder of radius R on the z axis: `margin`
/// from the wall, the floor and the surface. Throws pb::Error, prefixed by `what`, if the bed
/// is too shallow or narrow for it.
Region cylinder_core(double radius, double h, double margin, const std::string& what);

}  // namespace pb::lab
