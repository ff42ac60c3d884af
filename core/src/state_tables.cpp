#include "pb/core/state_tables.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "pb/core/csv.hpp"
#include "pb/core/error.hpp"

namespace pb::state {

std::vector<ParticleRow> read_particles_table(const std::filesystem::path& path) {
  const CsvTable t = CsvTable::read(path);
  const std::pair<const char*, const char*> cols[] = {
      {"id", ""},      {"shape", ""},    {"material", ""}, {"x", "m"},      {"y", "m"},      {"z", "m"},
      {"qw", ""},      {"qx", ""},       {"qy", ""},       {"qz", ""},      {"vx", "m/s"},   {"vy", "m/s"},
      {"vz", "m/s"},   {"wx", "rad/s"},  {"wy", "rad/s"},  {"wz", "rad/s"}};
  std::vector<int> c;
  for (const auto& [name, unit] : cols) c.push_back(t.column(name, unit));
  const int cm = t.has_column("mass") ? t.column("mass", "kg") : -1;
  const int cs = t.has_column("scale") ? t.column("scale") : -1;
  std::vector<ParticleRow> out(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    auto& p = out[r];
    const double id = t.number(r, c[0]);
    if (id != std::floor(id)) throw Error(fmt::format("{}: row {}: id must be an integer", path.string(), r + 2));
    p.id = static_cast<long>(id);
    p.shape = t.text(r, c[1]);
    p.material = t.text(r, c[2]);
    p.x = {t.number(r, c[3]), t.number(r, c[4]), t.number(r, c[5])};
    p.q = Eigen::Quaterniond(t.number(r, c[6]), t.number(r, c[7]), t.number(r, c[8]), t.number(r, c[9]));
    if (!(p.q.norm() > 0)) throw Error(fmt::format("{}: row {}: the orientation is zero", path.string(), r + 2));
    p.q.normalize();
    p.v = {t.number(r, c[10]), t.number(r, c[11]), t.number(r, c[12])};
    p.w = {t.number(r, c[13]), t.number(r, c[14]), t.number(r, c[15])};
    p.mass = cm >= 0 ? t.number(r, cm) : std::numeric_limits<double>::quiet_NaN();
    p.scale = cs >= 0 ? t.number(r, cs) : 1.0;
    if (!(p.scale > 0) || !std::isfinite(p.scale))
      throw Error(fmt::format("{}: row {}: scale must be a positive number", path.string(), r + 2));
  }
  if (out.empty()) throw Error(fmt::format("{}: no particles", path.string()));
  return out;
}

std::vector<SphereRow> read_spheres_table(const std::filesystem::path& path) {
  const CsvTable t = CsvTable::read(path);
  const int cx = t.column("x", "m"), cy = t.column("y", "m"), cz = t.column("z", "m"), cr = t.column("r", "m");
  const int cp = t.has_column("particle") ? t.column("particle") : -1;
  const int cm = t.has_column("material") ? t.column("material") : -1;
  std::vector<SphereRow> out(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    auto& s = out[i];
    s.x = {t.number(i, cx), t.number(i, cy), t.number(i, cz)};
    s.r = t.number(i, cr);
    if (!(s.r > 0)) throw Error(fmt::format("{}: row {}: radius must be > 0", path.string(), i + 2));
    if (cp >= 0) s.particle = static_cast<long>(t.number(i, cp));
    if (cm >= 0) s.material = t.text(i, cm);
  }
  if (out.empty()) throw Error(fmt::format("{}: no spheres", path.string()));
  return out;
}

}  // namespace pb::state
