#pragma once
// The LIGGGHTS 3.8 the tests may run: $PB_LIGGGHTS, or the one scripts/liggghts_env.sh
// unpacks into .cache/liggghts; empty when there is none (the test then skips).
#include <cstdlib>
#include <filesystem>
#include <string>

namespace pb::test {

inline std::string liggghts_command() {
  if (const char* env = std::getenv("PB_LIGGGHTS")) return env;
  const std::filesystem::path root = std::filesystem::path(PB_SOURCE_DIR) / ".cache/liggghts";
  if (!std::filesystem::exists(root / "usr/bin/liggghts")) return "";
  return "LD_LIBRARY_PATH=" + (root / "usr/lib/x86_64-linux-gnu").string() + " " + (root / "usr/bin/liggghts").string();
}

}  // namespace pb::test
