#pragma once
/// A small reader for the comma-separated tables powderbench writes (header line, then
/// rows of plain fields; no quoting). Errors name the file, line and column.
#include <filesystem>
#include <string>
#include <vector>

namespace pb {

class CsvTable {
 public:
  /// Reads `path`. Throws pb::Error if it cannot be opened, is empty, or a row has the
  /// wrong number of fields.
  static CsvTable read(const std::filesystem::path& path);

  std::size_t rows() const { return cells_.size(); }
  bool has_column(const std::string& name) const { return find(name) >= 0; }
  /// Index of column `name`; throws naming the file and the expected column.
  int column(const std::string& name) const;
  const std::string& text(std::size_t row, int col) const { return cells_[row][col]; }
  /// The cell as a finite number; throws naming file, line and column otherwise.
  double number(std::size_t row, int col) const;
  const std::vector<std::string>& header() const { return header_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  int find(const std::string& name) const;
  std::filesystem::path path_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> cells_;
};

}  // namespace pb
