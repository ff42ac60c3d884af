#pragma once
/// Reading a JSON file with errors that name it.
#include <filesystem>
#include <nlohmann/json.hpp>

namespace pb {

/// Parses `path`; throws pb::Error "PATH: cannot open file" or "PATH: not valid JSON (…)".
nlohmann::json read_json_file(const std::filesystem::path& path);

}  // namespace pb
