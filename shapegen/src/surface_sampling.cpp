#include "surface_sampling.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

namespace pb::shapegen {

std::vector<SurfaceSample> sample_surface(const TriMesh& mesh, int count, unsigned seed) {
  std::vector<double> cumulative(mesh.faces.size());
  double total = 0.0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    const auto& a = mesh.vertices[t[0]];
    total += 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
    cumulative[f] = total;
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<SurfaceSample> out;
  out.reserve(count);
  for (int s = 0; s < count; ++s) {
    const double pick = u(rng) * total;
    const std::size_t f =
        std::min<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), pick) -
                                  cumulative.begin(),
                              mesh.faces.size() - 1);
    const auto& t = mesh.faces[f];
    const auto &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    double r1 = std::sqrt(u(rng)), r2 = u(rng);
    SurfaceSample smp;
    smp.point = (1 - r1) * a + r1 * (1 - r2) * b + r1 * r2 * c;
    smp.normal = (b - a).cross(c - a).normalized();
    out.push_back(smp);
  }
  return out;
}

std::vector<SurfaceSample> sample_vertices(const TriMesh& mesh, int count, unsigned seed) {
  const std::size_t nv = mesh.vertices.size();
  std::vector<double> area(nv, 0.0);
  std::vector<Eigen::Vector3d> normal(nv, Eigen::Vector3d::Zero());
  for (const auto& t : mesh.faces) {
    const auto& a = mesh.vertices[t[0]];
    const Eigen::Vector3d n2 = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);  // 2·area·n
    for (int k = 0; k < 3; ++k) {
      area[t[k]] += n2.norm() / 6.0;
      normal[t[k]] += n2;
    }
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<double, std::size_t>> keys;
  keys.reserve(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const double r = u(rng);
    if (area[v] > 0.0) keys.emplace_back(std::log(std::max(r, 1e-300)) / area[v], v);  // log(u^(1/w))
  }
  const std::size_t take = std::min<std::size_t>(count, keys.size());
  std::partial_sort(keys.begin(), keys.begin() + take, keys.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
  std::vector<SurfaceSample> out;
  out.reserve(take);
  for (std::size_t i = 0; i < take; ++i) {
    const auto v = keys[i].second;
    out.push_back({mesh.vertices[v], normal[v].normalized()});
  }
  return out;
}

}  // namespace pb::shapegen
