// yaml-cpp is confined to this file: configs are read into JSON once, then read through
// ConfigNode everywhere.
#include <fmt/format.h>

#include <fstream>
#include <iterator>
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
      if (!kv.first.IsScalar())
        throw Error(fmt::format("{}: line {}: a key must be a plain name, not a list or a map", file, kv.first.Mark().line + 1));
      const std::string& k = kv.first.Scalar();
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

/// The 1-based line of the first byte that is not part of well-formed UTF-8, or 0.
long first_non_utf8_line(const std::string& text) {
  long line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') ++line;
    const int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : -1;
    if (extra < 0 || i + extra >= text.size()) return line;  // a stray byte, or a sequence cut off
    for (int k = 1; k <= extra; ++k)
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) return line;
    i += 1 + extra;
  }
  return 0;
}

}  // namespace

nlohmann::json read_config_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(fmt::format("{}: is a folder, not a config file", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot read the file", path.string()));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Configs are UTF-8 text (YAML and JSON both): anything else is refused here, by line.
  if (const long bad = first_non_utf8_line(text))
    throw Error(fmt::format("{}: line {}: not UTF-8 text (a binary file, or another encoding?)", path.string(), bad));
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}: line {}: {}", path.string(), e.mark.line + 1, e.msg));
  }
  const std::string file = path.string();
  NodeBudget budget{4 * static_cast<long>(text.size()) + 10000, file};
  try {
    return to_json(root, budget);
  } catch (const YAML::Exception& e) {  // a node yaml-cpp cannot represent
    throw Error(fmt::format("{}: line {}: {}", file, e.mark.line + 1, e.msg));
  }
}

}  // namespace pb
