#pragma once
// Velocity-Verlet kicks and drift of plain sphere bodies (one element at the centre,
// isotropic inertia), a run of consecutive bodies at a time, in loops the compiler
// vectorises. The formulas are the engine's (kick_body, refresh_records); a sphere's
// orientation, if it is tracked, follows q̇ = ½(0, ω)q to first order, as it only labels
// the sphere.
#include "element_records.hpp"

namespace pb::dem {

/// Bodies per pass of the drift: a pass's arrays stay in the L1 cache.
inline constexpr int kSphereChunk = 256;
/// Bodies per block of the engine's force sum, each block kicked as soon as it is summed:
/// the forces and torques it has just written, the thread sums it read and the momenta the
/// kick updates (about 6 KB at 32 bodies, 49 KB at 256) then stay in the L1 cache.
inline constexpr int kKickBlock = 32;

/// A run of n consecutive sphere bodies and their n consecutive elements. Body arrays hold
/// 3 doubles per body (q: 4, in Eigen's x, y, z, w order); element arrays start at the run's
/// first element.
struct SphereRun {
  int n = 0;
  double *v, *L, *x, *omega;
  double* q;  ///< orientations, or nullptr: not tracked
  const double *force, *torque, *inv_mass, *inertia, *inv_inertia;  // (inverse) inertia: 1 per body
  double* ex;            ///< element centres (3 per element)
  const double* ref_x;   ///< element centres at the last neighbour build (nullptr: not tracked)
  ElementPos* xr;        ///< x, y, z are written; r is constant
  ElementKin* kin;       ///< v, w and roll_cap are written; m is constant
  double* spin_inv;      ///< 1/|ω| at the force time (inverse_spin_rate), written
};

struct DriftResult {
  int first_bad = -1;     ///< index in the run of the first body whose x or v is not finite
  double max_disp2 = 0.0; ///< largest squared element displacement from ref_x
};

/// First half kick (v += F dt/2m, L += τ dt/2; ω is left to the final kick), drift (x += v dt,
/// and if q is given q̇ = ½(0, ω)q to first order, renormalised), element centres, and the
/// element records at the force time (v and ω predicted with the previous F and τ, |L|/dt,
/// 1/|ω|).
/// The engine adds the sub-stepped contacts' impulses (few bodies) around it.
DriftResult kick_drift_spheres(const SphereRun& run, double dt);

struct KickResult {
  double kinetic = 0.0;       ///< ½mv² + ½ω·L of the run
  /// The largest |v + F h/m|² (with the kick's F: the velocity the next drift moves a body
  /// by, before any sub-stepped impulse); HUGE_VAL if one is not a number.
  double max_drift_v2 = 0.0;
};

/// Final half kick by h.
KickResult kick_spheres(const SphereRun& run, double h, const double* mass);

}  // namespace pb::dem
