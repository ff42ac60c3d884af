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
  /// A column matches `name` as `name` or with a unit, `name [unit]`.
  bool has_column(const std::string& name) const { return find(name) >= 0; }
  /// Index of column `name`; throws naming the file and the expected column. With `si_unit`,
  /// a unit in the header must be that one (a length column, si_unit "m", may also be in
  /// mm or um: number() then returns metres); a header without a unit is taken as SI.
  int column(const std::string& name, const std::string& si_unit = "") const;
  const std::string& text(std::size_t row, int col) const { return cells_[row][col]; }
  /// The cell as a finite number (in SI where column() found a length unit); throws naming
  /// file, line and column otherwise.
  double number(std::size_t row, int col) const;
  const std::vector<std::string>& header() const { return header_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  int find(const std::string& name) const;
  std::filesystem::path path_;
  std::vector<std::string> header_;
  mutable std::vector<double> to_si_;  ///< per column, set by column(name, "m")
  std::vector<std::vector<std::string>> cells_;
};

}  // namespace pb
