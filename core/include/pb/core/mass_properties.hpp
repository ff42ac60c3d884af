#pragma once
/// Rigid-body mass properties at unit density: volume [m^3], centroid [m], inertia tensor
/// [m^5] about the centroid. Multiply by density for kg and kg m^2.
#include <Eigen/Core>
#include <span>

#include "pb/core/sphere.hpp"

namespace pb {

struct MassProperties {
  double volume = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// Properties of the union of overlapping spheres (never the naive sum): exact ball terms
/// minus a midpoint-rule correction over the overlaps, each point weighted 1 - 1/k where k
/// balls cover it. `cells_per_diameter` sets the quadrature grid of each sphere.
MassProperties sphere_union_mass_properties(std::span<const Sphere> spheres,
                                            int cells_per_diameter = 48);

/// Sum of the individual sphere volumes (over-counts overlaps; reported for comparison).
double sphere_volume_sum(std::span<const Sphere> spheres);

/// Diameter of the sphere of equal volume.
double equivalent_diameter(double volume);

/// Rigid map from the principal (body) frame to the source frame: x_src = R x_body + t.
/// R's columns are the principal axes in ascending moment order, det(R) = +1.
struct PrincipalFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();  ///< ascending principal moments
};

PrincipalFrame principal_frame(const MassProperties& props);

/// Ascending eigenvalues of a symmetric inertia tensor.
Eigen::Vector3d principal_moments(const Eigen::Matrix3d& inertia);

/// Properties expressed in another frame: x_new = R^T (x_old - t).
MassProperties to_frame(const MassProperties& props, const PrincipalFrame& frame);

/// Inertia about the origin from the second-moment matrix M = ∫ x xᵀ dV: I = tr(M)·1 − M.
Eigen::Matrix3d inertia_from_second_moment(const Eigen::Matrix3d& M);

}  // namespace pb
