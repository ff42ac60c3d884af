#pragma once
// The `segregation:` section of heap and vibrate, and the simulation's state as the tables
// the imaging analysis reads (in memory, no files).
#include <filesystem>
#include <optional>

#include "pb/core/config_node.hpp"
#include "pb/dem/scenario.hpp"
#include "pb/dem/simulation.hpp"
#include "pb/imaging/segregation.hpp"

namespace pb::lab {

/// The section (all keys optional):
///   colours: {NAME: "#rrggbb", …}   front_view: {px_per_mm, bin_mm | grid: RxC, min_fill, slab_mm}
///   layers: {thickness_mm, bins_x, bins_z}   whole: {bins: [nx, ny, nz]}   min_particles, draws, seed
///   photo: {file, px_per_mm, colours: {…}, background, classify: unmix|nearest, mix_gamma}
imaging::SegregationOptions read_segregation(const ConfigNode& section, const dem::Scenario& s);

imaging::SphereTable sphere_table(const dem::Simulation& sim);
imaging::ParticleSet particle_set(const dem::Simulation& sim);  ///< masses from the bodies

/// Analyses the state in `region` [m] (the options' region replaced) and, with `out_dir`,
/// writes the files there. The report JSON; a part that cannot be analysed (e.g. a bin
/// taller than the heap) gives {"error": why}, with a warning, and the run's results stand.
nlohmann::json analyse_state(const dem::Simulation& sim, imaging::SegregationOptions options,
                             const Eigen::AlignedBox3d& region, const std::optional<std::filesystem::path>& out_dir);

}  // namespace pb::lab
