#pragma once
// libFuzzer targets read through the same path-based readers users hit: each input goes to a
// file with the reader's extension. A pb::Error is the expected outcome of bad input; any
// other exception, a crash or a sanitizer report is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "pb/core/error.hpp"

namespace pb::fuzz {

/// A per-process file (in $TMPDIR) holding the current input.
inline std::filesystem::path input_file(const std::uint8_t* data, std::size_t size, const char* extension) {
  static const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("pb_fuzz_" + std::to_string(::getpid()) + extension);
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

/// Runs `read`; a pb::Error (a clean one-line refusal) is fine, anything else aborts.
template <class F>
int expect_clean(F&& read) {
  try {
    read();
  } catch (const pb::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a pb::Error: %s\n", e.what());
    std::abort();
  }
  return 0;
}

}  // namespace pb::fuzz
