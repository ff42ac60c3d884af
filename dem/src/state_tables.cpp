#include "pb/dem/state_tables.hpp"

#include <fmt/format.h>

#include "pb/core/error.hpp"
#include "pb/core/state_tables.hpp"

namespace pb::dem {

std::vector<Particle> read_particles_csv(const std::filesystem::path& path, const Scenario& s) {
  const auto rows = state::read_particles_table(path);
  std::vector<Particle> out(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string where = fmt::format("{}: row {}", path.string(), r + 2);
    out[r].shape = s.shape_index(rows[r].shape);
    if (out[r].shape < 0) throw Error(fmt::format("{}: shape '{}' is not defined in the config", where, rows[r].shape));
    out[r].material = s.materials.index(rows[r].material, where);
    out[r].scale = rows[r].scale;
    out[r].position = rows[r].x;
    out[r].orientation = rows[r].q;
    out[r].velocity = rows[r].v;
    out[r].angular_velocity = rows[r].w;
  }
  return out;
}

}  // namespace pb::dem
