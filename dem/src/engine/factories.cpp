// Factories: bodies inserted at random free places of a region, by count or at a mass rate.
#include <cmath>

#include "engine_state.hpp"
#include "pb/dem/random_orientation.hpp"

namespace pb::dem {

/// Mass of factory f's next body: its size is drawn once, when the one before it was placed
/// (kept in the checkpointed state), so the mass-rate bookkeeping knows it in advance.
double Simulation::Impl::next_body_mass(std::size_t f) const {
  const Factory& fd = sc.factories[f];
  const double s = factories[f].next_scale > 0 ? factories[f].next_scale : fd.size.lowest();
  return sc.materials.material(fd.material).density * sc.shapes[fd.shape].volume * s * s * s;
}

void Simulation::Impl::run_factories() {
  const long attempt_every = std::max(1L, static_cast<long>(std::lround(2e-3 / dt)));
  double rmax_all = 0.0;
  for (const auto& s : sc.shapes) rmax_all = std::max(rmax_all, s.max_radius());
  rmax_all = std::max(rmax_all, largest_element_radius(sc));
  for (std::size_t f = 0; f < sc.factories.size(); ++f) {
    const Factory& fd = sc.factories[f];
    FactoryState& st = factories[f];
    if (t < fd.start || step_index < st.next_attempt_step) continue;
    // A fixed size draws nothing from the generator (runs without a distribution unchanged).
    if (st.next_scale <= 0) st.next_scale = fd.size.sample(rng);
    const Shape& shape = sc.shapes[fd.shape];
    long want;
    if (fd.count_mode()) {
      want = fd.count - st.inserted;
    } else {
      const double target = std::min(fd.total_mass, fd.mass_rate * (t - fd.start + attempt_every * dt));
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
    std::vector<std::pair<Eigen::Vector3d, double>> near;
    const Eigen::Vector3d pad = Eigen::Vector3d::Constant(R + rmax_all);
    const Eigen::AlignedBox3d zone(fd.region_min - pad, fd.region_max + pad);
    for (std::size_t k = 0; k < e.size(); ++k)
      if (zone.contains(e.x[k])) near.emplace_back(e.x[k], e.r[k]);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const long tries = 20 * want + 100;
    long placed = 0;
    for (long attempt = 0; attempt < tries && placed < want; ++attempt) {
      const double scale = st.next_scale;
      if (!fd.count_mode() && !fd.size.is_fixed()) {
        const double target = std::min(fd.total_mass, fd.mass_rate * (t - fd.start + attempt_every * dt));
        if (st.mass + next_body_mass(f) > target * (1 + 1e-9)) break;
      }
      const Eigen::Vector3d c(lo.x() + u(rng) * (hi.x() - lo.x()), lo.y() + u(rng) * (hi.y() - lo.y()),
                              lo.z() + u(rng) * (hi.z() - lo.z()));
      const Eigen::Quaterniond q = random_orientation(rng);
      const Eigen::Matrix3d Rm = q.toRotationMatrix();
      bool free = true;
      for (const auto& s : shape.spheres) {
        const Eigen::Vector3d xs = c + Rm * (s.centre * scale);
        const double rs = s.radius * scale;
        for (const auto& [xn, rn] : near)
          if ((xs - xn).squaredNorm() < (rs + rn) * (rs + rn)) {
            free = false;
            break;
          }
        if (!free) break;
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
      for (const auto& s : shape.spheres) near.emplace_back(c + Rm * (s.centre * scale), s.radius * scale);
      ++placed;
      ++st.inserted;
      st.mass += b.mass[i];
      ++stats.inserted;
      st.next_scale = fd.size.sample(rng);
    }
  }
}

}  // namespace pb::dem
