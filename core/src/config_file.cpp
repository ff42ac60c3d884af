// yaml-cpp is confined to this file: configs are read into JSON once, then read through
// ConfigNode everywhere.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <limits>

#include "pb/core/config_node.hpp"
#include "pb/core/error.hpp"

namespace pb {
namespace {

/// Values a file may expand to: its own size in nodes (each takes at least a byte) plus room
/// for ordinary anchors; nested aliases ("billion laughs") that would grow it exponentially
/// stop here instead of filling the memory.
struct NodeBudget {
  long left;
  const std::string& file;
  void take() {
    if (--left < 0)
      throw Error(fmt::format("{}: expands to more values than a config of its size can hold (YAML aliases nested "
                              "within aliases?)",
                              file));
  }
};

nlohmann::json to_json(const YAML::Node& n, NodeBudget& budget) {
  budget.take();
  const std::string& file = budget.file;
  if (n.IsMap()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& kv : n) {
      const auto k = kv.first.as<std::string>();
      if (j.contains(k))
        throw Error(fmt::format("{}: line {}: duplicate key '{}'", file, kv.first.Mark().line + 1, k));
      j[k] = to_json(kv.second, budget);
    }
    return j;
  }
  if (n.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& e : n) j.push_back(to_json(e, budget));
    return j;
  }
  if (!n.IsScalar() || n.IsNull()) return nullptr;
  const std::string& text = n.Scalar();
  if (n.Tag() != "!") {  // plain (unquoted) scalar
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
    // YAML's special floats (read, then refused by ConfigNode::as_number as not finite).
    if (text == ".nan" || text == ".NaN" || text == ".NAN") return std::numeric_limits<double>::quiet_NaN();
    if (text == ".inf" || text == "+.inf" || text == ".Inf") return std::numeric_limits<double>::infinity();
    if (text == "-.inf" || text == "-.Inf") return -std::numeric_limits<double>::infinity();
    try {
      std::size_t used = 0;
      const double v = std::stod(text, &used);
      if (used == text.size()) return v;
    } catch (const std::exception&) {
    }
  }
  return text;
}

}  // namespace

nlohmann::json read_config_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(fmt::format("{}: is a folder, not a config file", path.string()));
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw Error(fmt::format("{}: cannot read the file", path.string()));
  } catch (const YAML::ParserException& e) {
    throw Error(fmt::format("{}: line {}: {}", path.string(), e.mark.line + 1, e.msg));
  }
  const std::string file = path.string();
  NodeBudget budget{4 * static_cast<long>(std::filesystem::file_size(path, ec)) + 10000, file};
  return to_json(root, budget);
}

}  // namespace pb
