#pragma once
/// One node of a config file (YAML or JSON, read into JSON once) with the file it came from
/// and its key path, so every error is one line "FILE: KEY.PATH: message". The scenario
/// reader and every lab section read through it.
#include <Eigen/Core>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pb {

class ConfigNode {
 public:
  ConfigNode() : j_(nlohmann::json::object()) {}
  ConfigNode(nlohmann::json value, std::string file, std::string key = "", std::filesystem::path dir = {})
      : j_(std::move(value)), file_(std::move(file)), key_(std::move(key)), dir_(std::move(dir)) {}

  [[noreturn]] void fail(const std::string& sub, const std::string& msg) const;
  [[noreturn]] void fail(const std::string& msg) const { fail("", msg); }
  /// Every key of this mapping must be one of `keys` (else an error listing them).
  void allow(std::initializer_list<std::string_view> keys) const;
  void allow(const std::vector<std::string>& keys) const;

  bool has(std::string_view k) const;              ///< present and not null
  bool is_false(std::string_view k) const;         ///< given as `false` (e.g. `funnel: false`)
  bool is_map() const { return j_.is_object(); }
  bool is_list() const { return j_.is_array(); }
  bool is_number() const { return j_.is_number(); }
  bool is_text() const { return j_.is_string(); }
  std::size_t size() const { return j_.size(); }

  /// A child node: need() throws "is required" if absent; sub() gives an empty mapping for
  /// an absent key and fails for a present key that is not a mapping.
  ConfigNode need(std::string_view k) const;
  ConfigNode sub(std::string_view k) const;
  /// The entries of a list (absent: none) or of a mapping (name, node) in file order.
  std::vector<ConfigNode> list(std::string_view k) const;
  std::vector<ConfigNode> items() const;
  std::vector<std::pair<std::string, ConfigNode>> entries() const;

  // This node's own value.
  double as_number() const;
  long as_integer() const;
  bool as_bool() const;
  std::string as_text() const;
  Eigen::Vector3d as_vec3() const;

  // A key's value: required (no default) or defaulted when absent.
  double number(std::string_view k) const { return need(k).as_number(); }
  double number(std::string_view k, double def) const { return has(k) ? number(k) : def; }
  /// > 0 (a default is not checked).
  double positive(std::string_view k) const;
  double positive(std::string_view k, double def) const { return has(k) ? positive(k) : def; }
  long integer(std::string_view k) const { return need(k).as_integer(); }
  long integer(std::string_view k, long def) const { return has(k) ? integer(k) : def; }
  bool boolean(std::string_view k, bool def) const { return has(k) ? need(k).as_bool() : def; }
  std::string text(std::string_view k) const { return need(k).as_text(); }
  std::string text(std::string_view k, const std::string& def) const { return has(k) ? text(k) : def; }
  Eigen::Vector3d vec3(std::string_view k) const { return need(k).as_vec3(); }
  Eigen::Vector3d vec3(std::string_view k, const Eigen::Vector3d& def) const { return has(k) ? vec3(k) : def; }
  /// A number or a list of numbers (absent: empty).
  std::vector<double> numbers(std::string_view k) const;
  /// A file name, relative to the config file's folder.
  std::filesystem::path file_path(std::string_view k) const;

  const nlohmann::json& json() const { return j_; }
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::filesystem::path& dir() const { return dir_; }
  /// KEY.sub (or sub at the top level).
  std::string path(std::string_view sub) const;
  /// "FILE: KEY.sub" for messages of other modules.
  std::string where(std::string_view sub = "") const;

 private:
  ConfigNode child(const nlohmann::json& v, const std::string& key) const { return {v, file_, key, dir_}; }
  nlohmann::json j_;
  std::string file_, key_;
  std::filesystem::path dir_;
};

/// Reads a YAML (or JSON: JSON is YAML) file into JSON: plain scalars that read as numbers
/// or true/false become numbers and booleans, quoted ones stay strings. Throws pb::Error
/// "FILE: line N: message" for a syntax error, a duplicate key or an unreadable file.
nlohmann::json read_config_file(const std::filesystem::path& path);

}  // namespace pb
