#pragma once
/// A particles table (pb/core/state_tables.hpp) read back as particles of a scenario.
#include <filesystem>
#include <vector>

#include "pb/dem/scenario.hpp"

namespace pb::dem {

/// Shape and material names resolved in `s`; an unknown name is an error naming the row.
std::vector<Particle> read_particles_csv(const std::filesystem::path& path, const Scenario& s);

}  // namespace pb::dem
