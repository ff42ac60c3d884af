#pragma once
/// A lab config file: a scenario (usually `include:`-ing the study's materials) plus a
/// section named after the test. Read once; each run copies and overrides it in memory.
#include <filesystem>
#include <string>

#include "pb/core/config_node.hpp"
#include "pb/dem/scenario.hpp"

namespace pb::lab {

struct LabConfig {
  std::string kind;                 ///< heap, pack, drop, discharge, vibrate
  std::filesystem::path file;
  dem::Scenario scenario;           ///< walls and factories of the file are kept
  ConfigNode section;               ///< the `<kind>:` section ({} if absent)
};

/// Reads CONFIG for test `kind`; errors name the file and key.
LabConfig load_lab_config(const std::filesystem::path& path, const std::string& kind);

/// A config from a scenario and a section built in code (no file).
LabConfig make_lab_config(const std::string& kind, dem::Scenario scenario, const nlohmann::json& section);

}  // namespace pb::lab
