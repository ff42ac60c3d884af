#include "pb/core/csv.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>

#include "pb/core/error.hpp"
#include "pb/core/units.hpp"

namespace pb {
namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    std::string field = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    while (!field.empty() && (field.back() == ' ' || field.back() == '\r')) field.pop_back();
    while (!field.empty() && field.front() == ' ') field.erase(field.begin());
    out.push_back(std::move(field));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

CsvTable CsvTable::read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open file", path.string()));
  CsvTable t;
  t.path_ = path;
  std::string line;
  if (!std::getline(in, line) || split_fields(line).empty() || split_fields(line)[0].empty())
    throw Error(fmt::format("{}: empty file (expected a CSV header line)", path.string()));
  t.header_ = split_fields(line);
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    auto fields = split_fields(line);
    if (fields.size() != t.header_.size())
      throw Error(fmt::format("{}:{}: {} fields, the header has {}", path.string(), line_no, fields.size(),
                              t.header_.size()));
    t.cells_.push_back(std::move(fields));
  }
  return t;
}

int CsvTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    const std::string& h = header_[i];
    if (h == name || (h.size() > name.size() + 2 && h.compare(0, name.size() + 2, name + " [") == 0 && h.back() == ']'))
      return static_cast<int>(i);
  }
  return -1;
}

int CsvTable::column(const std::string& name, const std::string& si_unit) const {
  const int c = find(name);
  if (c < 0) throw Error(fmt::format("{}: no column '{}' in the header", path_.string(), name));
  const std::string& h = header_[c];
  if (h == name || si_unit.empty()) return c;
  const std::string unit = h.substr(name.size() + 2, h.size() - name.size() - 3);
  if (unit == si_unit) return c;
  if (si_unit == "m" && (unit == "mm" || unit == "um" || unit == "µm")) {
    to_si_.resize(header_.size(), 1.0);
    to_si_[c] = length_unit_to_metres(unit);
    return c;
  }
  throw Error(fmt::format("{}: column '{}' is in {}; expected {} (header '{}' or '{} [{}]')", path_.string(), h, unit,
                          si_unit, name, name, si_unit));
}

double CsvTable::number(std::size_t row, int col) const {
  const std::string& s = cells_[row][col];
  double v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
    throw Error(fmt::format("{}: row {}, column '{}': '{}' is not a finite number", path_.string(), row + 2,
                            header_[col], s));
  return static_cast<std::size_t>(col) < to_si_.size() ? v * to_si_[col] : v;
}

}  // namespace pb
