#pragma once
/// pb::Error — the one exception type thrown at module boundaries (files, config, CLI,
/// external libraries). Its message is a complete one-line explanation for the user.
#include <stdexcept>
#include <string>

namespace pb {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Throws pb::Error(message) unless `condition` holds.
void require(bool condition, const std::string& message);

}  // namespace pb
