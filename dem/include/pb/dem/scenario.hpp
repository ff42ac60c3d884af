#pragma once
/// A DEM scenario: everything a run needs, already validated and in SI units. Built from
/// YAML/JSON by load_scenario() (schema in docs/dem.md) or in code by tests and lab tests.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pb/core/sphere.hpp"
#include "pb/core/tri_mesh.hpp"
#include "pb/dem/materials.hpp"
#include "pb/dem/size_distribution.hpp"

namespace pb::dem {

/// Rigid template: element spheres in the principal (body) frame, centroid at the origin.
struct Shape {
  std::string name;
  std::vector<Sphere> spheres;
  double volume = 0.0;                                     ///< union volume [m³]
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();       ///< principal moments / density [m⁵]
  double min_radius() const;
  double max_radius() const;
  double bounding_radius() const;                          ///< max |c| + r
};

/// Single sphere of radius r.
Shape sphere_shape(const std::string& name, double r);
/// Rigid clump from spheres in any frame: union mass properties (never the naive sum),
/// moved into its principal frame.
Shape clump_shape(const std::string& name, const std::vector<Sphere>& spheres);

struct Particle {
  int shape = 0, material = 0;
  double scale = 1.0;  ///< size factor of the shape: positions and radii × s, mass × s³, inertia × s⁵
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   ///< of the centre of mass
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< body → world
};

struct Factory {
  int shape = 0, material = 0;
  long count = 0;             ///< insert this many (count mode) ...
  double mass_rate = 0.0;     ///< ... or this many kg/s ...
  double total_mass = 0.0;    ///< ... up to this mass
  Eigen::Vector3d region_min = Eigen::Vector3d::Zero(), region_max = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double start = 0.0;
  SizeDistribution size;      ///< each body's scale of the shape (fixed 1: the shape as defined)
  bool count_mode() const { return count > 0; }
};

/// Prescribed rotation about the line through `pivot` (a point of the wall at rest) along
/// `axis`, right-handed: the angular velocity ω(t) runs piecewise linearly through the
/// (time [s], ω [rad/s]) rows of `rate`, is zero before the first row and holds the last
/// row's value after it. One row {t0, ω}: constant ω from t0.
struct Spin {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< unit
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  std::vector<std::array<double, 2>> rate;           ///< sorted by time; empty: no rotation
  bool active() const { return !rate.empty(); }
  double rate_at(double t) const;   ///< ω(t) [rad/s]
  double angle_at(double t) const;  ///< θ(t) = ∫ ω dt [rad]
};

/// Prescribed wall motion: a wall point X at rest is at pivot + u(t) + R(θ(t)) (X − pivot),
/// u the displacement (translate or vibrate), R the spin's rotation (identity without one).
struct Motion {
  enum class Kind { none, translate, vibrate } kind = Kind::none;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< translate
  double amplitude = 0.0, frequency = 0.0;              ///< vibrate: u = A sin(2πf (t − t0)) axis
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double start = 0.0;
  Spin spin;
  Eigen::Vector3d displacement(double t) const;
  Eigen::Vector3d velocity_at(double t) const;
  bool moves() const { return kind != Kind::none || spin.active(); }
  /// The rotation R(θ(t)) (identity without a spin).
  Eigen::Matrix3d rotation(double t) const;
  /// Rest position → position at time t.
  Eigen::Isometry3d pose(double t) const;
  /// ω(t) axis [rad/s] (zero without a spin).
  Eigen::Vector3d angular_velocity(double t) const;
  /// Velocity of the wall's material point now at x: u̇ + ω × (x − pivot − u).
  Eigen::Vector3d surface_velocity(double t, const Eigen::Vector3d& x) const;
};

struct Wall {
  enum class Kind { plane, box, cylinder, mesh } kind = Kind::plane;
  std::string name;
  int material = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();  ///< plane; cylinder axis
  double radius = 0.0;                                                                    ///< cylinder (particles inside)
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();          ///< box
  TriMesh mesh;                                                                           ///< mesh [m]
  Motion motion;
};

struct Output {
  double every = 0.0;             ///< seconds between snapshots (0: final only)
  bool vtk = true, csv = true;
  double checkpoint_every = 0.0;  ///< seconds between checkpoints (0: at the end only)
  double progress_every = 2.0;    ///< wall-clock seconds between progress lines
};

struct Scenario {
  std::filesystem::path source;   ///< file it came from (for messages), may be empty
  unsigned long seed = 1;
  Eigen::Vector3d gravity{0, 0, -9.81};
  double time_step = 0.0;         ///< explicit dt, or ...
  double rayleigh_fraction = 0.0; ///< ... this fraction of T_R (thesis eq. 3.3)
  double duration = 0.0;
  MaterialTable materials;
  std::vector<Shape> shapes;
  std::vector<Particle> particles;
  std::vector<Factory> factories;
  std::vector<Wall> walls;
  Output output;
  std::optional<Eigen::AlignedBox3d> domain;  ///< particles leaving it are removed
  double max_overlap = 0.3;       ///< blow-up check: overlap / radius
  /// Hertz contacts between plain spheres and of spheres with walls: the normal motion over
  /// each step sub-stepped as a two-body problem (substep_normal(): the input restitution
  /// within 0.5 % at 20 % of the Rayleigh time), or one force evaluation per step (false: the
  /// velocity-Verlet force of LIGGGHTS and EDEM). JKR and clump contacts are always the latter.
  bool substep_normal = true;
  /// Integrate plain spheres' orientation (q̇ = ½(0, ω)q). It labels a sphere and changes
  /// nothing else, so it is off by default, as in LIGGGHTS' atom_style sphere: a sphere keeps
  /// its initial orientation (about a tenth of the step in a dilute flow). Clumps always turn.
  bool sphere_orientation = false;
  /// Checks cross-references and values; throws pb::Error naming the key.
  void check() const;
  /// Index of the shape named `name`, or −1.
  int shape_index(const std::string& name) const;
};

/// Largest and smallest element radius any body of the scenario can have (shapes × the
/// scales of its particles and factories; bodies added later have scale 1).
double largest_element_radius(const Scenario& s);
double smallest_element_radius(const Scenario& s);

/// A line for each mesh wall implausibly sized for the scenario's particles: less than a
/// particle across, or more than 10⁴ particles (an mm STL read as metres, or the reverse).
std::vector<std::string> implausible_wall_sizes(const Scenario& s);

/// Rayleigh time step T_R = πR√(ρ/G)/(0.1631ν + 0.8766), thesis eq. 3.3.
double rayleigh_time(double radius, const Material& m);
/// dt the scenario asks for (explicit, or the fraction of the smallest T_R over every
/// element sphere and its material).
double resolve_time_step(const Scenario& s);

/// The spheres of a clump file (shapegen JSON, or any JSON/YAML with `spheres: [[x,y,z,r],…]`;
/// "sweep.json#N": the N-sphere row of a `shape --sweep` output).
std::vector<Sphere> load_clump_file(const std::filesystem::path& path);

/// Reads a YAML (or JSON) scenario; relative file paths are resolved from its folder, and a
/// file may start from another with `include: other.yaml` (docs/dem.md). Unknown keys, wrong
/// types, missing materials/pairs: pb::Error naming the key and file. The pieces (a lab
/// section, factories) are in scenario_reader.hpp.
Scenario load_scenario(const std::filesystem::path& path);

}  // namespace pb::dem
