// Factories: bodies inserted at random free places of a region, by count or at a mass rate.
#include <algorithm>
#include <array>
#include <cmath>

#include "engine_state.hpp"
#include "pb/dem/random_orientation.hpp"

namespace pb::dem {

namespace {

/// The elements near a factory's region in cells of side ≥ twice the largest element
/// radius, so a trial sphere is tested against the 27 cells around it instead of every
/// element (which made a large count factory cost as much as the rest of the pour).
class PlacementGrid {
 public:
  PlacementGrid(const Eigen::AlignedBox3d& zone, double largest_radius) : lo_(zone.min()) {
    const Eigen::Vector3d size = zone.sizes();
    h_ = std::max(2.0 * largest_radius, 1e-12);
    // At most ~2 million cells (a huge region with tiny grains): larger cells stay correct.
    while ((size / h_).array().ceil().prod() > 2e6) h_ *= 1.5;
    for (int d = 0; d < 3; ++d) n_[d] = std::max(1, static_cast<int>(std::ceil(size[d] / h_)));
    cells_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
  }
  void add(const Eigen::Vector3d& x, double r) { cells_[cell_of(x)].push_back({x, r}); }
  /// True if a sphere (x, r), r ≤ the largest radius, overlaps an element listed.
  bool overlaps(const Eigen::Vector3d& x, double r) const {
    std::array<int, 3> c;
    for (int d = 0; d < 3; ++d) c[d] = coordinate(x, d);
    for (int k = std::max(0, c[2] - 1); k <= std::min(n_[2] - 1, c[2] + 1); ++k)
      for (int j = std::max(0, c[1] - 1); j <= std::min(n_[1] - 1, c[1] + 1); ++j)
        for (int i = std::max(0, c[0] - 1); i <= std::min(n_[0] - 1, c[0] + 1); ++i)
          for (const auto& [xn, rn] : cells_[(static_cast<std::size_t>(k) * n_[1] + j) * n_[0] + i])
            if ((x - xn).squaredNorm() < (r + rn) * (r + rn)) return true;
    return false;
  }

 private:
  int coordinate(const Eigen::Vector3d& x, int d) const {
    return std::clamp(static_cast<int>(std::floor((x[d] - lo_[d]) / h_)), 0, n_[d] - 1);
  }
  std::size_t cell_of(const Eigen::Vector3d& x) const {
    return (static_cast<std::size_t>(coordinate(x, 2)) * n_[1] + coordinate(x, 1)) * n_[0] + coordinate(x, 0);
  }
  Eigen::Vector3d lo_;
  double h_ = 1.0;
  std::array<int, 3> n_{1, 1, 1};
  std::vector<std::vector<std::pair<Eigen::Vector3d, double>>> cells_;
};

}  // namespace

/// Mass of factory f's next body: its size is drawn once, when the one before it was placed
/// (kept in the checkpointed state), so the mass-rate bookkeeping knows it in advance.
double Simulation::Impl::next_body_mass(std::size_t f) const {
  const Factory& fd = sc.factories[f];
  const double s = factories[f].next_scale > 0 ? factories[f].next_scale : fd.size.lowest();
  return sc.materials.material(fd.material).density * sc.shapes[fd.shape].volume * s * s * s;
}

bool Simulation::Impl::factory_idle(std::size_t f, double at, long step) const {
  const Factory& fd = sc.factories[f];
  const FactoryState& st = factories[f];
  if (at < fd.start || step < st.next_attempt_step) return true;
  if (st.next_scale <= 0) return false;  // run_factories would draw the next size
  if (fd.count_mode()) return fd.count - st.inserted <= 0;
  return st.mass + next_body_mass(f) > fd.total_mass * (1 + 1e-9);  // as run_factories' test
}

void Simulation::Impl::run_factories() {
  const long attempt_every = std::max(1L, static_cast<long>(std::lround(2e-3 / dt)));
  for (std::size_t f = 0; f < sc.factories.size(); ++f) {
    const Factory& fd = sc.factories[f];
    FactoryState& st = factories[f];
    if (t < fd.start || step_index < st.next_attempt_step) continue;
    // A fixed size draws nothing from the generator (runs without a distribution unchanged).
    if (st.next_scale <= 0) st.next_scale = fd.size.sample(rng);
    const Shape& shape = sc.shapes[fd.shape];
    // Mass mode: what should be in by the next attempt.
    const double target = std::min(fd.total_mass, fd.mass_rate * (t - fd.start + attempt_every * dt));
    long want;
    if (fd.count_mode()) {
      want = fd.count - st.inserted;
    } else {
      const double next = next_body_mass(f);
      want = static_cast<long>(std::floor((target - st.mass) / next + 1e-9));
      if (st.mass + next > fd.total_mass * (1 + 1e-9)) want = 0;
      // Sizes drawn from a distribution: as many as the target holds at the mean size; the
      // loop below stops at the target by the actual masses.
      if (want > 0 && !fd.size.is_fixed()) {
        const double mean_mass = sc.materials.material(fd.material).density * shape.volume * fd.size.mean_cube();
        want = std::max(1L, static_cast<long>(std::floor((target - st.mass) / mean_mass + 1e-9)));
      }
    }
    if (want <= 0) continue;
    st.next_attempt_step = step_index + attempt_every;
    const double R = shape.bounding_radius() * fd.size.highest();
    Eigen::Vector3d lo = fd.region_min + Eigen::Vector3d::Constant(R), hi = fd.region_max - Eigen::Vector3d::Constant(R);
    for (int d = 0; d < 3; ++d)
      if (lo[d] > hi[d]) lo[d] = hi[d] = 0.5 * (fd.region_min[d] + fd.region_max[d]);
    // Elements already near the region.
    const Eigen::Vector3d pad = Eigen::Vector3d::Constant(R + rmax);
    const Eigen::AlignedBox3d zone(fd.region_min - pad, fd.region_max + pad);
    PlacementGrid near(zone, rmax);
    for (std::size_t k = 0; k < e.size(); ++k)
      if (zone.contains(e.x[k])) near.add(e.x[k], e.r[k]);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const long tries = 20 * want + 100;
    long placed = 0;
    for (long attempt = 0; attempt < tries && placed < want; ++attempt) {
      const double scale = st.next_scale;
      if (!fd.count_mode() && !fd.size.is_fixed() && st.mass + next_body_mass(f) > target * (1 + 1e-9)) break;
      const Eigen::Vector3d c(lo.x() + u(rng) * (hi.x() - lo.x()), lo.y() + u(rng) * (hi.y() - lo.y()),
                              lo.z() + u(rng) * (hi.z() - lo.z()));
      const Eigen::Quaterniond q = random_orientation(rng);
      const Eigen::Matrix3d Rm = q.toRotationMatrix();
      bool free = true;
      for (const auto& s : shape.spheres)
        if (near.overlaps(c + Rm * (s.centre * scale), s.radius * scale)) {
          free = false;
          break;
        }
      if (!free) continue;
      Particle p;
      p.shape = fd.shape;
      p.material = fd.material;
      p.scale = scale;
      p.position = c;
      p.velocity = fd.velocity;
      p.orientation = q;
      const int i = append_body(p);
      for (const auto& s : shape.spheres) near.add(c + Rm * (s.centre * scale), s.radius * scale);
      ++placed;
      ++st.inserted;
      st.mass += b.mass[i];
      ++stats.inserted;
      st.next_scale = fd.size.sample(rng);
    }
  }
}

}  // namespace pb::dem
