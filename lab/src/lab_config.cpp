#include "pb/lab/lab_config.hpp"

#include "pb/dem/scenario_reader.hpp"

namespace pb::lab {

LabConfig load_lab_config(const std::filesystem::path& path, const std::string& kind) {
  const ConfigNode root = dem::load_scenario_node(path);
  LabConfig c;
  c.kind = kind;
  c.file = path;
  c.scenario = dem::read_scenario(root, kind);
  c.section = root.sub(kind);
  return c;
}

LabConfig make_lab_config(const std::string& kind, dem::Scenario scenario, const nlohmann::json& section) {
  LabConfig c;
  c.kind = kind;
  c.scenario = std::move(scenario);
  c.section = ConfigNode(section, "(in memory)", kind);
  return c;
}

}  // namespace pb::lab
