// `include:` chains, merged on the config tree before any key is read.
#include <fmt/format.h>

#include "pb/core/error.hpp"
#include "pb/dem/scenario_reader.hpp"

namespace pb::dem {
namespace {

/// Makes an included file's shape (clump) and wall (mesh) file names absolute, so they
/// resolve from the included file's folder.
void absolutise_paths(nlohmann::json& root, const std::filesystem::path& dir) {
  auto fix = [&](nlohmann::json& n, const char* key) {
    if (n.is_object() && n.contains(key) && n[key].is_string()) {
      const std::filesystem::path p(n[key].get<std::string>());
      if (p.is_relative()) n[key] = std::filesystem::absolute(dir / p).lexically_normal().string();
    }
  };
  if (root.contains("shapes") && root["shapes"].is_object())
    for (auto& [k, v] : root["shapes"].items()) fix(v, "clump");
  if (root.contains("walls") && root["walls"].is_array())
    for (auto& w : root["walls"]) fix(w, "mesh");
}

nlohmann::json load_with_includes(const std::filesystem::path& path, int depth) {
  nlohmann::json root = read_config_file(path);
  if (!root.is_object() || !root.contains("include")) return root;
  if (depth >= 8) throw Error(fmt::format("{}: include: nested more than 8 deep (a cycle?)", path.string()));
  if (!root["include"].is_string()) throw Error(fmt::format("{}: include: must be a file name", path.string()));
  std::filesystem::path inc(root["include"].get<std::string>());
  if (inc.is_relative()) inc = path.parent_path() / inc;
  nlohmann::json base = load_with_includes(inc, depth + 1);
  if (!base.is_object())
    throw Error(fmt::format("{}: must be a mapping of keys (included from {})", inc.string(), path.string()));
  absolutise_paths(base, inc.parent_path());
  nlohmann::json out = nlohmann::json::object();
  for (auto& [k, v] : base.items()) {
    const bool here = root.contains(k);
    if ((k == "materials" || k == "shapes") && here && root[k].is_object() && v.is_object()) {
      nlohmann::json merged = v;
      for (auto& [name, e] : root[k].items()) merged[name] = e;
      out[k] = merged;
    } else if (k == "interactions" && here && root[k].is_array() && v.is_array()) {
      nlohmann::json list = v;
      for (auto& e : root[k]) list.push_back(e);
      out[k] = list;
    } else {
      out[k] = here ? root[k] : v;
    }
  }
  for (auto& [k, v] : root.items())
    if (k != "include" && !out.contains(k)) out[k] = v;
  return out;
}

}  // namespace

nlohmann::json load_scenario_tree(const std::filesystem::path& path) { return load_with_includes(path, 0); }

ConfigNode load_scenario_node(const std::filesystem::path& path) {
  return ConfigNode(load_scenario_tree(path), path.string(), "", path.parent_path());
}

}  // namespace pb::dem
