#include "pb/core/log.hpp"

#include <atomic>
#include <cstdio>

namespace pb::log {
namespace {
std::atomic<Level> g_level{Level::info};
}

void set_level(Level l) { g_level = l; }
Level level() { return g_level; }
void write(Level, const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); }

}  // namespace pb::log
