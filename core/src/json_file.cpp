#include "pb/core/json_file.hpp"

#include <fmt/format.h>

#include <fstream>

#include "pb/core/error.hpp"

namespace pb {

nlohmann::json read_json_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw Error(fmt::format("{}: cannot open file", p.string()));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not valid JSON ({})", p.string(), e.what()));
  }
}

}  // namespace pb
