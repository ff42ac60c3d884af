#include "pb/core/config_node.hpp"

#include <fmt/format.h>

#include <cmath>

#include "pb/core/error.hpp"

namespace pb {

std::string ConfigNode::path(std::string_view sub) const {
  if (sub.empty()) return key_;
  if (key_.empty()) return std::string(sub);
  return sub.front() == '[' ? key_ + std::string(sub) : key_ + "." + std::string(sub);
}

std::string ConfigNode::where(std::string_view sub) const {
  const std::string k = path(sub);
  return k.empty() ? file_ : fmt::format("{}: {}", file_, k);
}

void ConfigNode::fail(const std::string& sub, const std::string& msg) const {
  const std::string k = path(sub);
  throw Error(k.empty() ? fmt::format("{}: {}", file_, msg) : fmt::format("{}: {}: {}", file_, k, msg));
}

void ConfigNode::allow(std::initializer_list<std::string_view> keys) const {
  allow(std::vector<std::string>(keys.begin(), keys.end()));
}

void ConfigNode::allow(const std::vector<std::string>& keys) const {
  if (!j_.is_object()) fail("must be a mapping");
  for (const auto& [k, v] : j_.items()) {
    bool ok = false;
    for (const auto& a : keys) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const auto& a : keys) list += (list.empty() ? "" : ", ") + a;
      fail(k, fmt::format("unknown key (allowed here: {})", list));
    }
  }
}

bool ConfigNode::has(std::string_view k) const {
  if (!j_.is_object()) return false;
  const auto it = j_.find(std::string(k));
  return it != j_.end() && !it->is_null();
}

bool ConfigNode::is_false(std::string_view k) const {
  return has(k) && j_.at(std::string(k)).is_boolean() && !j_.at(std::string(k)).get<bool>();
}

ConfigNode ConfigNode::need(std::string_view k) const {
  if (!j_.is_object()) fail("must be a mapping");
  if (!has(k)) fail(std::string(k), "is required");
  return child(j_.at(std::string(k)), path(k));
}

ConfigNode ConfigNode::sub(std::string_view k) const {
  if (!has(k)) return child(nlohmann::json::object(), path(k));
  const ConfigNode c = need(k);
  if (!c.is_map()) c.fail("must be a mapping");
  return c;
}

std::vector<ConfigNode> ConfigNode::list(std::string_view k) const {
  if (!has(k)) return {};
  const ConfigNode c = need(k);
  if (!c.is_list()) c.fail("must be a list");
  return c.items();
}

std::vector<ConfigNode> ConfigNode::items() const {
  if (!j_.is_array()) fail("must be a list");
  std::vector<ConfigNode> out;
  for (std::size_t i = 0; i < j_.size(); ++i) out.push_back(child(j_[i], fmt::format("{}[{}]", key_, i)));
  return out;
}

std::vector<std::pair<std::string, ConfigNode>> ConfigNode::entries() const {
  if (!j_.is_object()) fail("must be a mapping");
  std::vector<std::pair<std::string, ConfigNode>> out;
  for (const auto& [k, v] : j_.items()) out.emplace_back(k, child(v, path(k)));
  return out;
}

double ConfigNode::as_number() const {
  if (!j_.is_number()) fail(fmt::format("must be a number (got {})", j_.dump()));
  const double v = j_.get<double>();
  if (!std::isfinite(v)) fail("must be finite");
  return v;
}

long ConfigNode::as_integer() const {
  const double v = as_number();
  if (v != std::floor(v) || std::fabs(v) > 9e15) fail(fmt::format("must be an integer (got {})", j_.dump()));
  return static_cast<long>(v);
}

bool ConfigNode::as_bool() const {
  if (!j_.is_boolean()) fail(fmt::format("must be true or false (got {})", j_.dump()));
  return j_.get<bool>();
}

std::string ConfigNode::as_text() const {
  if (!j_.is_string()) fail(fmt::format("must be a string (got {})", j_.dump()));
  return j_.get<std::string>();
}

Eigen::Vector3d ConfigNode::as_vec3() const {
  if (!j_.is_array() || j_.size() != 3) fail("must be a list of 3 numbers [x, y, z]");
  const auto e = items();
  return {e[0].as_number(), e[1].as_number(), e[2].as_number()};
}

double ConfigNode::positive(std::string_view k) const {
  const double v = number(k);
  if (!(v > 0)) fail(std::string(k), fmt::format("must be > 0 (got {})", v));
  return v;
}

std::vector<double> ConfigNode::numbers(std::string_view k) const {
  if (!has(k)) return {};
  const ConfigNode c = need(k);
  if (c.is_number()) return {c.as_number()};
  if (!c.is_list()) c.fail("must be a number or a list of numbers");
  std::vector<double> v;
  for (const auto& e : c.items()) v.push_back(e.as_number());
  return v;
}

std::filesystem::path ConfigNode::file_path(std::string_view k) const {
  const std::filesystem::path p(text(k));
  return p.is_absolute() || dir_.empty() ? p : dir_ / p;
}

}  // namespace pb
