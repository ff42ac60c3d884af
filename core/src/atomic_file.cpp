#include "pb/core/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <system_error>

#include "pb/core/error.hpp"

namespace pb {
namespace {

std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  auto name = fmt::format(".{}.tmp{}-{}{}", path.stem().string(), ::getpid(), counter++,
                          path.extension().string());
  return path.parent_path() / name;
}

void commit(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Error(fmt::format("cannot write '{}': {}", path.string(), ec.message()));
  }
}

}  // namespace

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  write_file_atomic(path, [&](std::ostream& os) { os.write(content.data(), content.size()); });
}

void write_file_atomic(const std::filesystem::path& path,
                       const std::function<void(std::ostream&)>& writer) {
  write_file_atomic_via(path, [&](const std::filesystem::path& tmp) {
    std::ofstream os(tmp, std::ios::binary);
    if (!os) throw Error(fmt::format("cannot open '{}' for writing", path.string()));
    writer(os);
    os.flush();
    if (!os) throw Error(fmt::format("write to '{}' failed (disk full?)", path.string()));
  });
}

void write_file_atomic_via(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path&)>& writer) {
  if (!path.parent_path().empty() && !std::filesystem::is_directory(path.parent_path()))
    throw Error(fmt::format("cannot write '{}': directory '{}' does not exist", path.string(),
                            path.parent_path().string()));
  const auto tmp = temporary_sibling(path);
  try {
    writer(tmp);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  commit(tmp, path);
}

}  // namespace pb
