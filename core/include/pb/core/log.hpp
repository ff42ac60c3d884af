#pragma once
/// Minimal levelled logging to stderr. Kernels never log; the CLI sets the level.
#include <fmt/format.h>

#include <string>

namespace pb::log {

enum class Level { quiet = 0, info = 1, debug = 2 };

void set_level(Level level);
Level level();
void write(Level at, const std::string& line);

template <class... Args>
void info(fmt::format_string<Args...> f, Args&&... args) {
  if (level() >= Level::info) write(Level::info, fmt::format(f, std::forward<Args>(args)...));
}
template <class... Args>
void debug(fmt::format_string<Args...> f, Args&&... args) {
  if (level() >= Level::debug) write(Level::debug, fmt::format(f, std::forward<Args>(args)...));
}
/// Warnings are shown unless --quiet.
template <class... Args>
void warn(fmt::format_string<Args...> f, Args&&... args) {
  if (level() >= Level::info)
    write(Level::info, "warning: " + fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace pb::log
