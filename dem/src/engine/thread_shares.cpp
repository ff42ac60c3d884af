// The threads' shares of the contact loop, the force sum and the drift: equal work by
// counts (not timings), so the same state and thread count give the same sums, bit for bit.
#include <algorithm>

#include "engine_state.hpp"

namespace pb::dem {

void Simulation::Impl::partition_contacts(int threads) {
  const int ne = static_cast<int>(e.size());
  std::vector<long> work(ne + 1, 0);
  for (int i = 0; i < ne; ++i) {
    long touching = 0;
    for (int k = nl.offset[i]; k < nl.offset[i + 1]; ++k) touching += nl.active[k];
    work[i + 1] = work[i] + (nl.offset[i + 1] - nl.offset[i]) + kContactWork * touching +
                  (elem_has_arm[i] ? kClumpWork : kSphereWork) +
                  kWallWork * (plane_cand_offset[i + 1] - plane_cand_offset[i] + static_cast<long>(mesh_candidates[i].size()));
  }
  part.first.assign(threads + 1, ne);
  part.written_end.assign(threads, ne);
  for (int t = 0; t < threads; ++t)
    part.first[t] = static_cast<int>(std::lower_bound(work.begin(), work.end(), work[ne] * t / threads) - work.begin());
  part.first[0] = 0;
  for (int t = 0; t < threads; ++t) {
    int hi = part.first[t + 1];
    for (int i = part.first[t]; i < part.first[t + 1]; ++i)
      if (nl.offset[i + 1] > nl.offset[i]) hi = std::max(hi, nl.j[nl.offset[i + 1] - 1] + 1);  // rows are sorted
    part.written_end[t] = hi;
  }
  // The drift's shares. Plain spheres: the bodies of the contact shares, so a thread
  // drifts the spheres whose records its contacts read next (a sphere's drift is a few
  // loads and stores, and a record written by the other core is a cache miss there).
  // Clumps: equal integration cost (kClumpWork per element, kSphereWork per plain sphere),
  // cut at body boundaries, as a clump's drift (its rotation) outweighs those misses.
  const int nb = static_cast<int>(b.size());
  auto body_at = [&](long k) { return k >= ne ? nb : e.body[k]; };
  part.drift_first.assign(threads + 1, nb);
  part.drift_first[0] = 0;
  if (general_bodies.empty()) {
    for (int t = 1; t < threads; ++t) part.drift_first[t] = body_at(part.first[t]);
  } else {
    std::vector<long> drift(ne + 1, 0);
    for (int i = 0; i < ne; ++i) drift[i + 1] = drift[i] + (elem_has_arm[i] ? kClumpWork : kSphereWork);
    for (int t = 1; t < threads; ++t)
      part.drift_first[t] = body_at(std::lower_bound(drift.begin(), drift.end(), drift[ne] * t / threads) - drift.begin());
  }
  part.threads = threads;
  part.build = stats.neighbour_builds;
  own_rows();
}

void Simulation::Impl::own_rows() {
  part.own_end.assign(part.threads, 0);
  for (int t = 0; t < part.threads; ++t) {
    const int lo = part.first[t], hi = part.first[t + 1];
    int own = hi;
    for (int i = lo; i < hi; ++i)
      if (nl.offset[i + 1] > nl.offset[i] && nl.j[nl.offset[i + 1] - 1] >= hi) {  // rows are sorted
        own = i;
        break;
      }
    part.own_end[t] = own;
  }
}

/// Bodies [lo, hi) whose forces thread tid in a team of nth sums (and kicks): those of its
/// share of the contact loop, whose forces are in its own cache and which no later thread
/// writes to, or an equal split while there is no partition for this team and element count.
std::array<int, 2> Simulation::Impl::body_share(int tid, int nth) const {
  const int nb = static_cast<int>(b.size()), ne = static_cast<int>(e.size());
  if (part.threads != nth || part.first.back() != ne) return {nb * tid / nth, nb * (tid + 1) / nth};
  auto body_at = [&](int k) { return k >= ne ? nb : e.body[k]; };
  return {tid == 0 ? 0 : body_at(part.first[tid]), body_at(part.first[tid + 1])};
}

/// Bodies [lo, hi) that thread tid drifts (see partition_contacts). With clumps, shares of
/// equal integration cost: the drift is a phase of its own (the contact loop waits for all
/// of it), and the contact shares, which give the thread with the floor's wall contacts
/// fewer bodies, would leave the other thread drifting longer. Which thread drifts a body
/// does not change its result.
std::array<int, 2> Simulation::Impl::drift_share(int tid, int nth) const {
  const int nb = static_cast<int>(b.size()), ne = static_cast<int>(e.size());
  if (part.threads != nth || part.first.back() != ne || part.drift_first.back() != nb)
    return {nb * tid / nth, nb * (tid + 1) / nth};
  return {part.drift_first[tid], part.drift_first[tid + 1]};
}

}  // namespace pb::dem
