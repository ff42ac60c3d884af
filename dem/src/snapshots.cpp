#include "pb/dem/snapshots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <regex>

#include "pb/dem/run.hpp"
#include "pb/dem/wall_geometry.hpp"

namespace pb::dem {
namespace {

std::string snapshot_name(const char* stem, long index, const char* ext) {
  return fmt::format("{}_{:06d}.{}", stem, index, ext);
}

/// Indices of the frames `stem`_NNNNNN.vtp already in `dir` (after a resume).
std::vector<long> existing_frames(const std::filesystem::path& dir, const std::string& stem) {
  std::vector<long> out;
  const std::regex re(stem + R"(_(\d{6})\.vtp)");
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, m, re)) out.push_back(std::stol(m[1]));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

long next_grid_index(double t, double dt, double every) {
  long k = static_cast<long>(std::floor(t / every)) - 1;
  while (t >= k * every - 0.5 * dt) ++k;
  return std::max(k, 1L);
}

SnapshotSeries::SnapshotSeries(const Simulation& sim, std::filesystem::path dir, double every, bool resumed)
    : sim_(sim), dir_(std::move(dir)), every_(every), resumed_(resumed), moving_walls_(walls_move(sim.scenario())) {
  if (every_ <= 0) return;
  next_ = next_grid_index(sim_.time(), sim_.dt(), every_);
  // Frames a killed run wrote after its checkpoint are written again (the same state): list
  // each once.
  for (long f : existing_frames(dir_, "spheres"))
    if (f < next_) spheres_pvd_.emplace_back(f * every_, snapshot_name("spheres", f, "vtp"));
  if (moving_walls_)
    for (long f : existing_frames(dir_, "walls"))
      if (f < next_) walls_pvd_.emplace_back(f * every_, snapshot_name("walls", f, "vtp"));
}

void SnapshotSeries::start() {
  if (every_ <= 0 || resumed_) return;
  write(0);
  next_ = 1;
}

void SnapshotSeries::after_step() {
  if (next_ > 0 && sim_.time() >= next_ * every_ - 0.5 * sim_.dt()) write(next_++);
}

void SnapshotSeries::write_walls() const {
  if (!sim_.scenario().walls.empty()) write_walls_vtp(dir_ / "walls.vtp", sim_);
}

void SnapshotSeries::write(long index) {
  const auto& o = sim_.scenario().output;
  if (o.csv) {
    write_particles_csv(dir_ / snapshot_name("particles", index, "csv"), sim_);
    write_spheres_csv(dir_ / snapshot_name("spheres", index, "csv"), sim_);
  }
  if (!o.vtk) return;
  const auto name = snapshot_name("spheres", index, "vtp");
  write_spheres_vtp(dir_ / name, sim_);
  spheres_pvd_.emplace_back(sim_.time(), name);
  write_pvd(dir_ / "spheres.pvd", spheres_pvd_);
  if (moving_walls_) {
    const auto walls = snapshot_name("walls", index, "vtp");
    write_walls_vtp(dir_ / walls, sim_);
    walls_pvd_.emplace_back(sim_.time(), walls);
    write_pvd(dir_ / "walls.pvd", walls_pvd_);
  }
}

}  // namespace pb::dem
