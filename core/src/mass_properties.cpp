#include "pb/core/mass_properties.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

namespace pb {

Eigen::Matrix3d inertia_from_second_moment(const Eigen::Matrix3d& M) {
  return M.trace() * Eigen::Matrix3d::Identity() - M;
}

double sphere_volume_sum(std::span<const Sphere> spheres) {
  double v = 0.0;
  for (const auto& s : spheres) v += 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius, 3);
  return v;
}

MassProperties sphere_union_mass_properties(std::span<const Sphere> spheres,
                                            int cells_per_diameter) {
  const std::size_t n = spheres.size();
  const Eigen::Vector3d ref = spheres.empty() ? Eigen::Vector3d::Zero() : spheres[0].centre;
  // Exact ball terms: V, V c, V (c cᵀ + r²/5 · 1).
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& s : spheres) {
    const double v = 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius, 3);
    const Eigen::Vector3d c = s.centre - ref;
    volume += v;
    first += v * c;
    second += v * (c * c.transpose() + s.radius * s.radius / 5.0 * Eigen::Matrix3d::Identity());
  }
  // Overlap correction: ∫_{ball i} f (1 − 1/k) by the midpoint rule on a grid per ball,
  // with the cell weight chosen so the grid points inside the ball carry exactly its volume
  // (a fully covered ball is then corrected exactly). Per-ball partial sums are added in
  // index order, so the result does not depend on the thread schedule.
  const int m = std::max(cells_per_diameter, 4);
  std::vector<double> dv(n, 0.0);
  std::vector<Eigen::Vector3d> df(n, Eigen::Vector3d::Zero());
  std::vector<Eigen::Matrix3d> ds(n, Eigen::Matrix3d::Zero());
#pragma omp parallel
  {
    std::vector<std::size_t> near;
#pragma omp for schedule(dynamic)
    for (std::size_t i = 0; i < n; ++i) {
      const auto& si = spheres[i];
      near.clear();
      for (std::size_t j = 0; j < n; ++j)
        if (j != i && (spheres[j].centre - si.centre).norm() < si.radius + spheres[j].radius)
          near.push_back(j);
      if (near.empty()) continue;
      const double h = 2.0 * si.radius / m;
      long inside = 0;
      double sv = 0.0;
      Eigen::Vector3d sf = Eigen::Vector3d::Zero();
      Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
      for (int a = 0; a < m; ++a)
        for (int b = 0; b < m; ++b)
          for (int c = 0; c < m; ++c) {
            const Eigen::Vector3d off(-si.radius + (a + 0.5) * h, -si.radius + (b + 0.5) * h,
                                      -si.radius + (c + 0.5) * h);
            if (off.squaredNorm() > si.radius * si.radius) continue;
            ++inside;
            const Eigen::Vector3d x = si.centre + off;
            int k = 1;
            for (auto j : near)
              if ((x - spheres[j].centre).squaredNorm() < spheres[j].radius * spheres[j].radius) ++k;
            if (k == 1) continue;
            const double w = 1.0 - 1.0 / k;
            const Eigen::Vector3d xr = x - ref;
            sv += w;
            sf += w * xr;
            ss += w * xr * xr.transpose();
          }
      const double w_cell = 4.0 / 3.0 * std::numbers::pi * std::pow(si.radius, 3) / inside;
      dv[i] = w_cell * sv;
      df[i] = w_cell * sf;
      ds[i] = w_cell * ss;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    volume -= dv[i];
    first -= df[i];
    second -= ds[i];
  }
  MassProperties p;
  p.volume = volume;
  if (volume <= 0.0) return p;
  const Eigen::Vector3d c_rel = first / volume;
  p.centroid = ref + c_rel;
  p.inertia = inertia_from_second_moment(second - volume * c_rel * c_rel.transpose());
  return p;
}

double equivalent_diameter(double volume) {
  return std::cbrt(6.0 * volume / std::numbers::pi);
}

Eigen::Vector3d principal_moments(const Eigen::Matrix3d& inertia) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (inertia + inertia.transpose()));
  return es.eigenvalues();
}

PrincipalFrame principal_frame(const MassProperties& props) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (props.inertia + props.inertia.transpose()));
  Eigen::Matrix3d R = es.eigenvectors();
  // Deterministic signs: the largest-magnitude component of axes 0 and 1 positive, axis 2
  // completes a right-handed frame.
  for (int k = 0; k < 2; ++k) {
    Eigen::Index imax;
    R.col(k).cwiseAbs().maxCoeff(&imax);
    if (R(imax, k) < 0) R.col(k) = -R.col(k);
  }
  R.col(2) = R.col(0).cross(R.col(1));
  PrincipalFrame f;
  f.rotation = R;
  f.translation = props.centroid;
  f.moments = es.eigenvalues();
  return f;
}

MassProperties to_frame(const MassProperties& props, const PrincipalFrame& frame) {
  MassProperties p = props;
  p.centroid = frame.rotation.transpose() * (props.centroid - frame.translation);
  p.inertia = frame.rotation.transpose() * props.inertia * frame.rotation;
  return p;
}

}  // namespace pb
