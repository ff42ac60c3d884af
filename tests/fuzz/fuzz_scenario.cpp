// A scenario file (YAML; JSON is YAML too) through the full reader and its checks.
#include "fuzz_input.hpp"
#include "pb/dem/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto p = pb::fuzz::input_file(data, size, ".yaml");
  return pb::fuzz::expect_clean([&] { pb::dem::load_scenario(p); });
}
