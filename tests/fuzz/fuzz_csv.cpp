// Sphere and particle tables (render, image, measure, bins3d, particles: from a file).
#include "fuzz_input.hpp"
#include "pb/core/state_tables.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto p = pb::fuzz::input_file(data, size, ".csv");
  pb::fuzz::expect_clean([&] { pb::state::read_spheres_table(p); });
  return pb::fuzz::expect_clean([&] { pb::state::read_particles_table(p); });
}
