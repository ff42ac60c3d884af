#pragma once
/// The DEM state tables every module exchanges: particles_*.csv (one row per body) and
/// spheres_*.csv (one row per element sphere, world frame). SI units. dem writes them; lab
/// and `measure` read them through these readers.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

namespace pb::state {

inline constexpr const char* kParticlesHeader =
    "id,shape,material,x [m],y [m],z [m],qw,qx,qy,qz,vx [m/s],vy [m/s],vz [m/s],wx [rad/s],wy [rad/s],wz [rad/s],mass [kg],"
    "scale";
inline constexpr const char* kSpheresHeader = "particle,material,x [m],y [m],z [m],r [m]";

struct ParticleRow {
  long id = 0;
  std::string shape, material;
  Eigen::Vector3d x, v, w;  ///< centre of mass [m], velocity [m/s], angular velocity [rad/s]
  Eigen::Quaterniond q;     ///< body → world, normalised
  double mass = 0;          ///< [kg] (NaN when the table has no mass column)
  double scale = 1;         ///< size factor of the shape (1 when the table has no scale column)
};

struct SphereRow {
  long particle = -1;       ///< -1 when the table has no particle column
  std::string material;     ///< empty when the table has no material column
  Eigen::Vector3d x;        ///< [m]
  double r = 0;             ///< [m], > 0
};

/// Reads a particles table; errors name the file, row and column. At least one row.
std::vector<ParticleRow> read_particles_table(const std::filesystem::path& path);
/// Reads a spheres table (x, y, z, r required; particle and material optional, so other
/// codes' dumps converted to x,y,z,r load too). At least one row.
std::vector<SphereRow> read_spheres_table(const std::filesystem::path& path);

}  // namespace pb::state
