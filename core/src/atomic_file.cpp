#include "pb/core/atomic_file.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <fstream>
#include <mutex>
#include <set>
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

/// The process id in a temporary sibling's name (".STEM.tmpPID-N.EXT"), or 0.
pid_t temporary_owner(const std::string& name) {
  const auto at = name.find(".tmp");
  if (name.empty() || name[0] != '.' || at == std::string::npos) return 0;
  std::size_t end = at + 4;
  while (end < name.size() && std::isdigit(static_cast<unsigned char>(name[end]))) ++end;
  if (end == at + 4 || end >= name.size() || name[end] != '-') return 0;
  return static_cast<pid_t>(std::stol(name.substr(at + 4, end - at - 4)));
}

/// Removes, once per folder and process, the temporary files that writers killed before
/// their rename left behind (their process no longer exists).
void remove_orphaned_temporaries(const std::filesystem::path& dir) {
  static std::mutex mutex;
  static std::set<std::filesystem::path> swept;
  const std::lock_guard lock(mutex);
  if (!swept.insert(dir).second) return;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir.empty() ? "." : dir, ec)) {
    const pid_t owner = temporary_owner(entry.path().filename().string());
    if (owner > 0 && owner != ::getpid() && ::kill(owner, 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      std::filesystem::remove(entry.path(), ignored);
    }
  }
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

void require_output_folder(const std::filesystem::path& path) {
  if (!path.parent_path().empty() && !std::filesystem::is_directory(path.parent_path()))
    throw Error(fmt::format("cannot write '{}': directory '{}' does not exist", path.string(),
                            path.parent_path().string()));
}

void write_file_atomic_via(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path&)>& writer) {
  require_output_folder(path);
  remove_orphaned_temporaries(path.parent_path());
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
