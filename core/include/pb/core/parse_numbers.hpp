#pragma once
/// Numbers from command-line and config text: the whole string must be one finite number.
#include <optional>
#include <string>
#include <vector>

namespace pb {

/// `text` as a finite number (leading spaces allowed, as std::stod), or nothing.
std::optional<double> parse_finite(const std::string& text);

/// Comma-separated finite numbers, exactly `count` of them (count 0: one or more). Throws
/// pb::Error naming `what` (the option or key).
std::vector<double> parse_number_list(const std::string& text, const std::string& what, std::size_t count = 0);

}  // namespace pb
