// NLopt refinement of sphere centres and radii against the voxelised solid.
//
// Soft union indicator per grid point p:  s(p) = σ(−φ(p)/w),  φ = min_i (|p − c_i| − r_i),
// σ the logistic function and w a smoothing width. (A product over spheres would count
// coincident spheres several times and bias the boundary outward; the min does not.)
// With solid fraction m(p):
//   I = Σ s m,  U = Σ (s + m − s m),  IoU = I / U,  V = h³ Σ s,  C = h³ Σ s p / V.
// Objective (minimised):  −IoU + λ_V (V/V_t − 1)² + λ_C |C − C_t|² / d_v².
// ∂s/∂φ = −s (1 − s) / w, flowing to the sphere that attains the minimum.
#include <nlopt.hpp>

#include <cmath>
#include <omp.h>

#include "clump_steps.hpp"

namespace pb::shapegen {
namespace {

constexpr double kLambdaVolume = 20.0;
constexpr double kLambdaCentroid = 20.0;
constexpr double kCutoff = 7.0;  // cells with φ > kCutoff·w see σ < 1e-3

inline double sigmoid(double t) { return 1.0 / (1.0 + std::exp(-t)); }

struct Problem {
  const SolidGrid& grid;
  Eigen::Vector3d target_centroid;
  double target_volume;
  double d_v;
  double w;
  int n;
  std::vector<double> phi;                       // min_i φ_i per cell
  std::vector<int> owner;                        // argmin sphere per cell (−1: none near)
  std::vector<std::vector<double>> thread_phi;   // thread-local minima
  std::vector<std::vector<int>> thread_owner;
  std::vector<std::vector<double>> thread_grad;
  int evaluations = 0;

  Sphere sphere(const double* x, int i) const {
    return Sphere{target_centroid + d_v * Eigen::Vector3d(x[4 * i], x[4 * i + 1], x[4 * i + 2]),
                  d_v * x[4 * i + 3]};
  }

  double evaluate(const std::vector<double>& x, std::vector<double>& grad) {
    ++evaluations;
    const std::size_t cells = grid.size();
    const int threads = omp_get_max_threads();
    const double far = kCutoff * w;
    thread_phi.resize(threads);
    thread_owner.resize(threads);
#pragma omp parallel
    {
      const int t = omp_get_thread_num();
      auto& tp = thread_phi[t];
      auto& to = thread_owner[t];
      tp.assign(cells, far);
      to.assign(cells, -1);
#pragma omp for schedule(dynamic)
      for (int i = 0; i < n; ++i) {
        const Sphere s = sphere(x.data(), i);
        for_cells_in_ball(grid, s, far, [&](std::size_t c, const Eigen::Vector3d& p) {
          const double f = (p - s.centre).norm() - s.radius;
          if (f < tp[c] || (f == tp[c] && to[c] > i)) {
            tp[c] = f;
            to[c] = i;
          }
        });
      }
    }
    // Combine in a fixed order, ties to the lower sphere index: deterministic.
    phi = thread_phi[0];
    owner = thread_owner[0];
    for (int t = 1; t < threads; ++t)
      for (std::size_t c = 0; c < cells; ++c)
        if (thread_owner[t][c] >= 0 &&
            (thread_phi[t][c] < phi[c] || (thread_phi[t][c] == phi[c] && thread_owner[t][c] < owner[c]))) {
          phi[c] = thread_phi[t][c];
          owner[c] = thread_owner[t][c];
        }

    double I = 0, U = 0, S = 0;
    Eigen::Vector3d M = Eigen::Vector3d::Zero();
    for (int k = 0; k < grid.n[2]; ++k)
      for (int j = 0; j < grid.n[1]; ++j)
        for (int i = 0; i < grid.n[0]; ++i) {
          const std::size_t c = grid.index(i, j, k);
          const double s = owner[c] >= 0 ? sigmoid(-phi[c] / w) : 0.0, m = grid.fill[c];
          if (s == 0.0 && m == 0.0) continue;
          I += s * m;
          U += s + m - s * m;
          S += s;
          M += s * grid.centre(i, j, k);
        }
    const double h3 = grid.cell_volume();
    const double V = std::max(S * h3, 1e-300);
    const Eigen::Vector3d C = M * h3 / V;
    const double iou = U > 0 ? I / U : 0.0;
    const double ev = V / target_volume - 1.0;
    const Eigen::Vector3d ec = (C - target_centroid) / d_v;
    const double F = -iou + kLambdaVolume * ev * ev + kLambdaCentroid * ec.squaredNorm();
    if (grad.empty()) return F;

    const double dV = 2.0 * kLambdaVolume * ev * h3 / target_volume;
    thread_grad.resize(threads);
#pragma omp parallel
    {
      auto& g = thread_grad[omp_get_thread_num()];
      g.assign(4 * n, 0.0);
#pragma omp for schedule(static)
      for (int k = 0; k < grid.n[2]; ++k)
        for (int j = 0; j < grid.n[1]; ++j)
          for (int i = 0; i < grid.n[0]; ++i) {
            const std::size_t c = grid.index(i, j, k);
            const int o = owner[c];
            if (o < 0) continue;
            const double m = grid.fill[c];
            const Eigen::Vector3d p = grid.centre(i, j, k);
            const double d_iou = U > 0 ? (m * U - I * (1.0 - m)) / (U * U) : 0.0;
            const double d_cen = 2.0 * kLambdaCentroid * ec.dot(p - C) * h3 / (V * d_v);
            const double s = sigmoid(-phi[c] / w);
            const double g_phi = (-d_iou + dV + d_cen) * (-s * (1.0 - s) / w);  // dF/dφ
            const Sphere sp = sphere(x.data(), o);
            const Eigen::Vector3d d = p - sp.centre;
            const double dist = d.norm();
            if (dist > 1e-300)
              for (int a = 0; a < 3; ++a) g[4 * o + a] += g_phi * (-d[a] / dist) * d_v;  // ∂φ/∂c
            g[4 * o + 3] += -g_phi * d_v;                                               // ∂φ/∂r
          }
    }
    std::fill(grad.begin(), grad.end(), 0.0);
    for (const auto& g : thread_grad)  // fixed reduction order
      for (int q = 0; q < 4 * n; ++q) grad[q] += g[q];
    return F;
  }
};

}  // namespace

std::vector<Sphere> refine_spheres(const std::vector<Sphere>& initial, const SolidGrid& grid,
                                   const MassProperties& target, double d_v, int max_evaluations) {
  const int n = static_cast<int>(initial.size());
  if (n == 0 || max_evaluations <= 0) return initial;
  std::vector<double> x(4 * n), lb(4 * n), ub(4 * n);
  const Eigen::Vector3d lo = grid.origin, hi = grid.origin + grid.h * Eigen::Vector3d(grid.n[0], grid.n[1], grid.n[2]);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d c = (initial[i].centre - target.centroid) / d_v;
    for (int k = 0; k < 3; ++k) {
      lb[4 * i + k] = (lo[k] - target.centroid[k]) / d_v;
      ub[4 * i + k] = (hi[k] - target.centroid[k]) / d_v;
      x[4 * i + k] = std::clamp(c[k], lb[4 * i + k], ub[4 * i + k]);
    }
    lb[4 * i + 3] = 0.01;
    ub[4 * i + 3] = 1.5;
    x[4 * i + 3] = std::clamp(initial[i].radius / d_v, 0.01, 1.5);
  }
  Problem prob{grid, target.centroid, target.volume, d_v, 0.0, n, {}, {}, {}, {}, {}, 0};
  // Two passes: a wide smoothing width to move spheres, then a narrow one to sharpen.
  const double widths[] = {0.8 * grid.h, 0.35 * grid.h};
  for (double w : widths) {
    prob.w = w;
    nlopt::opt opt(nlopt::LD_LBFGS, 4 * n);
    opt.set_lower_bounds(lb);
    opt.set_upper_bounds(ub);
    opt.set_min_objective(
        [](const std::vector<double>& xv, std::vector<double>& g, void* data) {
          return static_cast<Problem*>(data)->evaluate(xv, g);
        },
        &prob);
    opt.set_maxeval(std::max(10, max_evaluations / 2));
    opt.set_ftol_rel(1e-7);
    double f = 0.0;
    try {
      opt.optimize(x, f);
    } catch (const nlopt::roundoff_limited&) {
      // Converged as far as floating point allows; x holds the best point.
    } catch (const std::runtime_error&) {
      // NLopt's generic failure (e.g. line search gave up): keep the best point found.
    }
  }
  std::vector<Sphere> out(n);
  for (int i = 0; i < n; ++i) out[i] = prob.sphere(x.data(), i);
  return out;
}

}  // namespace pb::shapegen
