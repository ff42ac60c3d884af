#pragma once
/// Reading scenarios from config trees (YAML/JSON through pb::ConfigNode; schema in
/// docs/dem.md). load_scenario() in scenario.hpp is the one-call form; the pieces here let
/// a lab test read its own section from the same file and build factories the same way.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "pb/core/config_node.hpp"
#include "pb/dem/scenario.hpp"

namespace pb::dem {

/// The config tree of `path` with its `include:` chain merged: an included file's materials
/// and shapes are added unless redefined, its interactions come first (so pairs given here
/// win), any other key is used when absent here; its relative file names are made absolute.
nlohmann::json load_scenario_tree(const std::filesystem::path& path);

/// The root node of `path` (its tree, file name and folder).
ConfigNode load_scenario_node(const std::filesystem::path& path);

/// A scenario from a root node. `lab_section`: a lab test's top-level section, allowed here
/// (and read by the test); `duration` and `time_step` are then optional (1e9 s: the test
/// stops itself; 20 % of the Rayleigh time).
Scenario read_scenario(const ConfigNode& root, const std::string& lab_section = "");

/// One factory entry {shape, material, count | mass_rate + total_mass, start[, velocity,
/// region: {box: {min, max}}]}; `with_region`: the entry gives its region and velocity (a
/// scenario's factories), else the caller sets them (a lab test's feed).
Factory read_factory(const ConfigNode& n, const Scenario& s, bool with_region);

/// Index of the shape / material named by key `k` of `n`; an error naming it if unknown.
int shape_ref(const ConfigNode& n, std::string_view k, const Scenario& s);
int material_ref(const ConfigNode& n, std::string_view k, const Scenario& s);

}  // namespace pb::dem
