#pragma once
/// Pieces every lab test's set-up and result share.
#include <nlohmann/json.hpp>
#include <vector>

#include "pb/dem/scenario.hpp"

namespace pb::lab {

/// Settled: rms body speed below `speed` [m/s] for `time` [s] of simulated time.
struct SettleSpec {
  double speed = 0.01, time = 0.1;
};

/// A feed: factories whose region (and velocity) the test sets.
using Feed = std::vector<dem::Factory>;

/// What the engine did: steps, time step, wall time, throughput, particles.
struct RunSummary {
  double time = 0, dt = 0, wall_seconds = 0, sphere_steps_per_s = 0;
  long steps = 0, inserted = 0, lost = 0, neighbour_builds = 0;
  std::size_t particles = 0, spheres = 0;
  int threads = 1;
};
nlohmann::json to_json(const RunSummary& r);

}  // namespace pb::lab
