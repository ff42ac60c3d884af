// A checkpoint (damaged, foreign or hostile) loaded into a simulation of a fixed scenario,
// then stepped: whatever load_checkpoint accepts must be a state the engine can run.
// PB_FUZZ_WRITE_SEED=PATH writes a valid checkpoint of that scenario (the seed corpus).
#include <cstdlib>

#include "fuzz_input.hpp"
#include "pb/dem/simulation.hpp"

namespace {

pb::dem::Scenario scenario() {
  using namespace pb::dem;
  Scenario s;
  s.seed = 3;
  s.rayleigh_fraction = 0.2;
  s.duration = 1;
  const int g = s.materials.add(Material{"g", 2500, 1e7, 0.25});
  s.materials.set_interaction(g, g, Interaction{});
  s.shapes = {sphere_shape("ball", 0.5e-3), clump_shape("duo", {{{-0.3e-3, 0, 0}, 0.4e-3}, {{0.3e-3, 0, 0}, 0.4e-3}})};
  Wall floor;
  floor.normal = {0, 0, 1};
  s.walls = {floor};
  Factory f;
  f.count = 12;
  f.region_min = {-0.003, -0.003, 0.001};
  f.region_max = {0.003, 0.003, 0.006};
  Factory f2 = f;
  f2.shape = 1;
  s.factories = {f, f2};
  s.domain = Eigen::AlignedBox3d(Eigen::Vector3d(-0.01, -0.01, -0.001), Eigen::Vector3d(0.01, 0.01, 0.02));
  s.check();
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* seed = std::getenv("PB_FUZZ_WRITE_SEED")) {
    pb::dem::Simulation sim(scenario());
    for (int k = 0; k < 200; ++k) sim.step();
    sim.save_checkpoint(seed);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const pb::dem::Scenario s = scenario();
  const auto p = pb::fuzz::input_file(data, size, ".bin");
  return pb::fuzz::expect_clean([&] {
    pb::dem::Simulation sim(s);
    sim.load_checkpoint(p);
    for (int k = 0; k < 5; ++k) sim.step();
  });
}
