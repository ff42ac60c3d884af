#pragma once
// The LIGGGHTS 3.8 the tests may run: $PB_LIGGGHTS, or the one scripts/liggghts_env.sh
// unpacks into .cache/liggghts; empty when there is none (the test then skips).
#include <climits>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace pb::test {

inline std::string liggghts_command() {
  if (const char* env = std::getenv("PB_LIGGGHTS")) return env;
  const std::filesystem::path root = std::filesystem::path(PB_SOURCE_DIR) / ".cache/liggghts";
  if (!std::filesystem::exists(root / "usr/bin/liggghts")) return "";
  return "LD_LIBRARY_PATH=" + (root / "usr/lib/x86_64-linux-gnu").string() + " " + (root / "usr/bin/liggghts").string();
}

/// Up to `count` numbers after the word `key` on the first line of `deck` that starts with
/// `prefix` and holds it (LIGGGHTS commands are one line each).
inline std::vector<double> numbers_after(const std::string& deck, const std::string& prefix, const std::string& key,
                                         int count = INT_MAX) {
  std::istringstream in(deck);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) != 0) continue;
    const auto at = (" " + line + " ").find(" " + key + " ");
    if (at == std::string::npos) continue;
    std::istringstream rest(line.substr(at + key.size()));
    std::vector<double> out;
    double v = 0;
    while (static_cast<int>(out.size()) < count && rest >> v) out.push_back(v);
    return out;
  }
  return {};
}

}  // namespace pb::test
