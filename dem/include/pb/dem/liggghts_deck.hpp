#pragma once
/// A scenario as a runnable LIGGGHTS 3.8 deck, for runs past one machine
/// (`mpirun -np N liggghts -in in.liggghts`), and LIGGGHTS dumps read back as sphere tables.
/// Mapped exactly: Hertz–Mindlin no-slip with restitution damping and Coulomb friction,
/// spheres and clumps (multisphere templates with the exact mass and inertia), mass-rate and
/// count factories, every wall as an STL mesh (planes and cylinders cut to the domain), wall
/// translation and vibration, gravity, the time step. Mapped with a warning: rolling friction
/// (LIGGGHTS' `cdt` acts on the relative rotation, ours on each particle's own). Refused:
/// JKR, size distributions, initial particles, wall motion with a start time. docs/liggghts.md.
#include <filesystem>
#include <string>
#include <vector>

#include "pb/core/sphere.hpp"
#include "pb/dem/scenario.hpp"

namespace pb::dem {

struct DeckOptions {
  double duration = 0;       ///< simulated time to run (0: the scenario's duration)
  std::string source;        ///< the config it came from, for the deck's header
};

struct DeckReport {
  std::vector<std::string> warnings;  ///< approximations made (also in the deck's header)
  long steps = 0;
  double dt = 0;
};

/// Writes <dir>/in.liggghts, walls/*.stl, templates/*.txt and types.json (material name per
/// atom type). Throws pb::Error naming what LIGGGHTS cannot take, before writing anything.
DeckReport write_liggghts_deck(const Scenario& s, const std::filesystem::path& dir, const DeckOptions& options = {});

/// A LIGGGHTS `dump custom … id type x y z radius` file (its last snapshot) as element spheres;
/// `type_names[t - 1]` names atom type t's material. Throws naming the file and line.
struct DumpSphere {
  long id = 0;
  std::string material;
  Sphere sphere;
};
std::vector<DumpSphere> read_liggghts_dump(const std::filesystem::path& path, const std::vector<std::string>& type_names);

/// The material names by atom type from a deck's types.json.
std::vector<std::string> read_deck_types(const std::filesystem::path& deck_dir);

}  // namespace pb::dem
