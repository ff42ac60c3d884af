#pragma once
/// Snapshots of a run on the time grid k·every (k = 0, 1, …): particles_NNNNNN.csv and
/// spheres_NNNNNN.csv/.vtp as the scenario's `output` asks, the walls (walls.vtp, or
/// walls_NNNNNN.vtp when they move) and the ParaView series spheres.pvd and walls.pvd.
/// A resumed run lists the frames already written once each and goes on from the grid
/// point it has not reached.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pb/dem/simulation.hpp"

namespace pb::dem {

/// The first grid point k·every (k ≥ 1) not yet reached by the step test t ≥ k·every − dt/2,
/// so that a run resumed at time t writes what the uninterrupted run would have.
long next_grid_index(double t, double dt, double every);

class SnapshotSeries {
 public:
  /// `every` ≤ 0: no series (the walls are still written once by write_walls()).
  SnapshotSeries(const Simulation& sim, std::filesystem::path dir, double every, bool resumed);
  /// Writes frame 0 of a fresh run.
  void start();
  /// Writes the frames due at the simulation's time; call after every step.
  void after_step();
  /// walls.vtp at the current time (static walls: the only wall file).
  void write_walls() const;

 private:
  void write(long index);
  const Simulation& sim_;
  std::filesystem::path dir_;
  double every_;
  bool resumed_, moving_walls_;
  long next_ = -1;
  std::vector<std::pair<double, std::string>> spheres_pvd_, walls_pvd_;
};

}  // namespace pb::dem
