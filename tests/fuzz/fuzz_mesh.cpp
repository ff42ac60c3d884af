// STL (ascii or binary) through the mesh reader walls and grains use.
#include "fuzz_input.hpp"
#include "pb/core/mesh_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto p = pb::fuzz::input_file(data, size, ".stl");
  return pb::fuzz::expect_clean([&] { pb::read_mesh_file(p, 1e-3, "fuzz"); });
}
