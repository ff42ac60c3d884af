#include "pb/shapegen/synthetic_grains.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <numbers>

#include "pb/core/error.hpp"

namespace pb::shapegen {
namespace {

struct Icosahedron {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> f;
};

Icosahedron icosahedron() {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Icosahedron ico;
  ico.v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : ico.v) p.normalize();
  ico.f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
           {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
           {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  return ico;
}

/// Ray from the origin along unit d: exit distance from ball s (which contains the origin).
double exit_distance(const Sphere& s, const Eigen::Vector3d& d) {
  const double b = d.dot(s.centre);
  const double disc = b * b - s.centre.squaredNorm() + s.radius * s.radius;
  return disc > 0 ? b + std::sqrt(disc) : 0.0;
}

}  // namespace

TriMesh make_geodesic_surface(int target_triangles,
                              const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& surface) {
  const int k = std::max(1, static_cast<int>(std::lround(std::sqrt(target_triangles / 20.0))));
  const Icosahedron ico = icosahedron();
  TriMesh mesh;
  // Canonical keys so points on shared icosahedron edges are made once.
  std::map<std::array<int, 4>, int> index;
  auto vertex = [&](int face, int i, int j) {
    const auto& F = ico.f[face];
    // Barycentric (k - i - j, i, j) over corners F[0], F[1], F[2].
    std::array<std::pair<int, int>, 3> w{{{F[0], k - i - j}, {F[1], i}, {F[2], j}}};
    std::array<int, 4> key{};
    int nz = 0;
    for (auto& [c, wt] : w) nz += wt > 0;
    if (nz == 1) {
      for (auto& [c, wt] : w) if (wt > 0) key = {0, c, 0, 0};
    } else if (nz == 2) {
      int a = -1, wa = 0, b = -1;
      for (auto& [c, wt] : w)
        if (wt > 0) { if (a < 0) { a = c; wa = wt; } else { b = c; } }
      if (a > b) { std::swap(a, b); wa = k - wa; }
      key = {1, a, b, wa};  // wa: weight of the lower-numbered corner
    } else {
      key = {2, face, i, j};
    }
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    if (key[0] == 0) p = ico.v[key[1]];
    else if (key[0] == 1) p = (key[3] * ico.v[key[1]] + (k - key[3]) * ico.v[key[2]]) / k;
    else p = (w[0].second * ico.v[F[0]] + i * ico.v[F[1]] + j * ico.v[F[2]]) / k;
    mesh.vertices.push_back(surface(p.normalized()));
    index.emplace(key, static_cast<int>(mesh.vertices.size()) - 1);
    return static_cast<int>(mesh.vertices.size()) - 1;
  };
  for (int f = 0; f < 20; ++f)
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        const int a = vertex(f, i, j), b = vertex(f, i + 1, j), c = vertex(f, i, j + 1);
        mesh.faces.push_back({a, b, c});
        if (i + j + 1 < k) mesh.faces.push_back({b, vertex(f, i + 1, j + 1), c});
      }
  return mesh;
}

TriMesh make_box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriMesh m;
  for (int c = 0; c < 8; ++c)
    m.vertices.emplace_back(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z());
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TriMesh make_tetrahedron_mesh(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                              const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  TriMesh m;
  m.vertices = {a, b, c, d};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  if ((b - a).cross(c - a).dot(d - a) < 0)
    for (auto& f : m.faces) std::swap(f[1], f[2]);
  return m;
}

TriMesh make_ellipsoid_mesh(const Eigen::Vector3d& semi_axes, int target_triangles) {
  return make_geodesic_surface(target_triangles,
                               [&](const Eigen::Vector3d& d) { return Eigen::Vector3d(d.cwiseProduct(semi_axes)); });
}

TriMesh make_capsule_mesh(double radius, double half_length, int target_triangles) {
  // Convex, so star-shaped about its centre: exit distance = max over the segment's balls;
  // the capsule is the union of balls centred on the segment, sampled densely enough.
  return make_geodesic_surface(target_triangles, [&](const Eigen::Vector3d& d) {
    // Exact: solve |t d − clamp(t d_x)| = r along the ray by bisection on t.
    auto dist = [&](double t) {
      const Eigen::Vector3d p = t * d;
      const double x = std::clamp(p.x(), -half_length, half_length);
      return (p - Eigen::Vector3d(x, 0, 0)).norm() - radius;
    };
    double a = 0.0, b = radius + half_length + 1e-9;
    for (int it = 0; it < 80; ++it) {
      const double m = 0.5 * (a + b);
      (dist(m) < 0 ? a : b) = m;
    }
    return Eigen::Vector3d(0.5 * (a + b) * d);
  });
}

TriMesh make_ball_union_mesh(const std::vector<Sphere>& balls, int target_triangles) {
  const Eigen::Vector3d o = balls.front().centre;
  std::vector<Sphere> rel = balls;
  for (auto& s : rel) s.centre -= o;
  return make_geodesic_surface(target_triangles, [&](const Eigen::Vector3d& d) {
    double t = 0.0;
    for (const auto& s : rel) t = std::max(t, exit_distance(s, d));
    return Eigen::Vector3d(o + t * d);
  });
}

std::vector<Sphere> agglomerate_balls() {
  // A 0.40 mm core with five 0.18–0.24 mm satellites whose centres lie inside the core.
  std::vector<Sphere> b{{Eigen::Vector3d(0, 0, 0), 0.40}};
  const Eigen::Vector3d dirs[] = {{1, 0.2, 0.1}, {-0.6, 1, 0.3}, {-0.5, -0.8, 0.4}, {0.2, -0.1, -1}, {0.3, 0.6, 0.9}};
  const double radii[] = {0.24, 0.22, 0.20, 0.21, 0.18};
  for (int i = 0; i < 5; ++i) b.push_back({0.36 * dirs[i].normalized(), radii[i]});
  return b;
}

const std::vector<std::string>& test_grain_names() {
  static const std::vector<std::string> names{"ellipsoid", "bumpy", "peanut", "agglomerate"};
  return names;
}

TriMesh make_test_grain(const std::string& kind, int target_triangles) {
  if (kind == "sphere") return make_ellipsoid_mesh(Eigen::Vector3d::Constant(0.5), target_triangles);
  if (kind == "ellipsoid") return make_ellipsoid_mesh(Eigen::Vector3d(0.6, 0.42, 0.33), target_triangles);
  if (kind == "box") return make_box_mesh(Eigen::Vector3d(-0.6, -0.4, -0.25), Eigen::Vector3d(0.6, 0.4, 0.25));
  if (kind == "tetrahedron")
    return make_tetrahedron_mesh({0, 0, 0}, {1, 0, 0}, {0, 0.8, 0}, {0.1, 0.2, 0.7});
  if (kind == "capsule") return make_capsule_mesh(0.3, 0.5, target_triangles);
  if (kind == "agglomerate") return make_ball_union_mesh(agglomerate_balls(), target_triangles);
  if (kind == "bumpy") {
    // Slightly flattened sphere with seven Gaussian bumps (star-shaped).
    const Eigen::Vector3d dirs[] = {{1, 0, 0}, {-0.3, 1, 0.2}, {-0.4, -0.7, 0.6}, {0.1, 0.3, -1},
                                    {0.6, -0.6, -0.4}, {-1, 0.1, -0.3}, {0.2, 0.5, 0.9}};
    const double amp[] = {0.18, 0.14, 0.16, 0.12, 0.15, 0.13, 0.17};
    return make_geodesic_surface(target_triangles, [&](const Eigen::Vector3d& d) {
      double r = 1.0;
      for (int i = 0; i < 7; ++i) r += amp[i] * std::exp(6.0 * (d.dot(dirs[i].normalized()) - 1.0));
      return Eigen::Vector3d(0.45 * r * d.cwiseProduct(Eigen::Vector3d(1.0, 0.9, 0.8)));
    });
  }
  if (kind == "peanut") {
    // Two 0.40 mm lobes 0.62 mm apart, blended by a p-norm so the waist is smooth.
    const Sphere a{Eigen::Vector3d(-0.31, 0, 0), 0.40}, b{Eigen::Vector3d(0.31, 0, 0), 0.40};
    return make_geodesic_surface(target_triangles, [&](const Eigen::Vector3d& d) {
      const double ta = exit_distance(a, d), tb = exit_distance(b, d);
      const double t = std::pow(std::pow(ta, 8) + std::pow(tb, 8), 1.0 / 8);
      return Eigen::Vector3d(t * d);
    });
  }
  throw Error(fmt::format("grain: unknown test grain '{}' (use ellipsoid, bumpy, peanut, "
                          "agglomerate, sphere, box, capsule or tetrahedron)",
                          kind));
}

}  // namespace pb::shapegen
