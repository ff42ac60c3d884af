#pragma once
/// Atomic file output: content goes to a temporary file in the target's directory, which is
/// renamed over the target only once it is completely written. A failed or interrupted run
/// never leaves a truncated output behind.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace pb {

/// Throws pb::Error if `path`'s folder does not exist: call before the work whose result goes
/// there, so a typo in -o costs nothing.
void require_output_folder(const std::filesystem::path& path);

/// Writes `content` to `path` atomically. Throws pb::Error naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// Calls `writer` with a stream to a temporary file, then renames it to `path`.
void write_file_atomic(const std::filesystem::path& path,
                       const std::function<void(std::ostream&)>& writer);

/// Runs `writer(tmp_path)` for writers that need a file name (e.g. VTK), then renames
/// tmp_path to `path`. The temporary keeps the target's extension.
void write_file_atomic_via(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path&)>& writer);

}  // namespace pb
