#pragma once
/// A complete DEM run with outputs: snapshots (CSV, ParaView VTK series), checkpoints,
/// summary.json and a progress line. The CLI's `dem run` is a thin layer over this.
#include <filesystem>

#include "pb/dem/scenario.hpp"
#include "pb/dem/simulation.hpp"

namespace pb::dem {

struct RunOptions {
  std::filesystem::path out_dir;
  bool resume = false;    ///< continue from out_dir/checkpoint.bin
  bool progress = true;   ///< progress line on stderr
  int threads = 0;        ///< as chosen by --threads (0: none; a resume then uses the checkpoint's)
};

/// Runs `scenario_file` to its duration. With resume, the scenario recorded in
/// out_dir/run.json is used and the run continues bit for bit from the checkpoint.
RunStats run_scenario_file(const std::filesystem::path& scenario_file, const RunOptions& options);

/// Runs an in-memory scenario (lab tests, calibration) with the same outputs.
RunStats run_scenario(Scenario scenario, const RunOptions& options);

/// particles CSV: id,shape,material,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,mass,scale (headers
/// with their SI units, e.g. `x [m]`: pb::state::kParticlesHeader)
void write_particles_csv(const std::filesystem::path& path, const Simulation& sim);
/// spheres CSV (world frame element spheres): particle,material,x,y,z,r (`x [m]`, …)
void write_spheres_csv(const std::filesystem::path& path, const Simulation& sim);
/// VTK XML PolyData of the element spheres (raw appended binary): radius, particle id,
/// material id, velocity.
void write_spheres_vtp(const std::filesystem::path& path, const Simulation& sim);
/// ParaView collection of (time, file) pairs.
void write_pvd(const std::filesystem::path& path, const std::vector<std::pair<double, std::string>>& entries);

}  // namespace pb::dem
