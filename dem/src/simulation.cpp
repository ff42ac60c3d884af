// The DEM engine: velocity-Verlet (kick–drift–kick) translation, angular momentum with a
// midpoint quaternion update for rigid clumps, Hertz–Mindlin/JKR contacts between element
// spheres, plane and triangle-mesh walls, factories, domain removal and checkpoints.
//
// This file: set-up, bodies (insert, remove), the neighbour-list rebuild, the step and the
// public facade; the rest is split by concept (see engine_state.hpp).
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "engine/engine_state.hpp"
#include "pb/dem/wall_geometry.hpp"
#include "pb/core/error.hpp"

namespace pb::dem {

namespace {

/// The farthest vertex of a turning mesh from its spin axis (0 if it does not turn).
double spin_radius(const Wall& wall) {
  const Spin& sp = wall.motion.spin;
  double r = 0.0;
  if (!sp.active()) return r;
  for (const auto& v : wall.mesh.vertices) {
    const Eigen::Vector3d off = v - sp.pivot;
    r = std::max(r, (off - off.dot(sp.axis) * sp.axis).norm());
  }
  return r;
}

}  // namespace

void Simulation::Impl::setup() {
  sc.check();
  dt = resolve_time_step(sc);
  rng.seed(sc.seed);
  rmax = largest_element_radius(sc);
  double jkr = 0.0;
  for (std::size_t a = 0; a < sc.materials.size(); ++a)
    for (std::size_t c = 0; c < sc.materials.size(); ++c)
      if (sc.materials.has_pair(a, c) && sc.materials.law(a, c).gamma > 0.0) {
        const PairLaw& law = sc.materials.law(a, c);
        jkr = std::max(jkr, -jkr_break_overlap(rmax / 2, law.E_star, law.gamma));
        // Work the adhesion can do on a body: the pull-off force 3πγR* over a radius.
        adhesion_work = std::max(adhesion_work, 3.0 * std::numbers::pi * law.gamma * rmax * rmax);
      }
  skin = 0.25 * rmax;
  reach = skin + 1.5 * jkr;
  for (int w = 0; w < static_cast<int>(sc.walls.size()); ++w) {
    const auto& wall = sc.walls[w];
    if (wall.kind == Wall::Kind::plane) {
      planes.push_back({w, wall.material, wall.point, wall.normal.normalized()});
    } else if (wall.kind == Wall::Kind::cylinder) {
      planes.push_back({w, wall.material, wall.point, wall.normal.normalized(), wall.radius});
    } else if (wall.kind == Wall::Kind::box) {
      for (int d = 0; d < 3; ++d) {
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[d] = 1.0;
        planes.push_back({w, wall.material, wall.min, n});
        planes.push_back({w, wall.material, wall.max, -n});
      }
    } else {
      meshes.push_back({w, TriangleGrid(wall.mesh, 2.0 * (rmax + skin))});
    }
  }
  mesh_ref_disp.assign(meshes.size(), Eigen::Vector3d::Zero());
  mesh_ref_angle.assign(meshes.size(), 0.0);
  mesh_spin_radius.assign(meshes.size(), 0.0);
  for (std::size_t m = 0; m < meshes.size(); ++m) mesh_spin_radius[m] = spin_radius(sc.walls[meshes[m].wall]);
  for (const auto& sh : sc.shapes)
    shape_is_sphere.push_back(sh.spheres.size() == 1 && sh.spheres[0].centre.norm() == 0.0 &&
                              sh.inertia.minCoeff() == sh.inertia.maxCoeff());
  factories.resize(sc.factories.size());
  for (const auto& p : sc.particles) append_body(p);
  pending_new_to_old.clear();
  rebuild();
  compute_forces();
}

int Simulation::Impl::append_body(const Particle& p) {
  const Shape& s = sc.shapes[p.shape];
  const double rho = sc.materials.material(p.material).density;
  b.id.push_back(next_id++);
  b.shape.push_back(p.shape);
  b.material.push_back(p.material);
  b.x.push_back(p.position);
  b.v.push_back(p.velocity);
  b.q.push_back(p.orientation.normalized());
  const double sc3 = p.scale * p.scale * p.scale;
  b.scale.push_back(p.scale);
  b.mass.push_back(rho * s.volume * sc3);
  b.inertia.push_back(rho * s.inertia * (sc3 * p.scale * p.scale));
  const Eigen::Matrix3d R = b.q.back().toRotationMatrix();
  b.omega.push_back(p.angular_velocity);
  b.L.push_back(R * b.inertia.back().asDiagonal() * R.transpose() * p.angular_velocity);
  b.force.push_back(b.mass.back() * sc.gravity);
  b.torque.push_back(Eigen::Vector3d::Zero());
  b.impulse.push_back(Eigen::Vector3d::Zero());
  b.shift.push_back(Eigen::Vector3d::Zero());
  body_first.push_back(static_cast<int>(e.size()));
  for (int k = 0; k < static_cast<int>(s.spheres.size()); ++k) {
    e.body.push_back(static_cast<int>(b.size()) - 1);
    e.x.push_back(p.position + R * (s.spheres[k].centre * p.scale));
    e.r.push_back(s.spheres[k].radius * p.scale);
    e_local.push_back(k);
    plane_history.insert(plane_history.end(), planes.size(), ContactHistory{});
    plane_active.insert(plane_active.end(), planes.size(), 0);
    mesh_memory.emplace_back();
    mesh_candidates.emplace_back();
  }
  rebuild_needed = true;
  bodies_changed = true;
  derived_stale = true;
  return static_cast<int>(b.size()) - 1;
}

/// Removes the bodies flagged in `gone`, keeping the order of the rest.
void Simulation::Impl::remove_bodies(const std::vector<char>& gone) {
  std::vector<int> order;
  for (std::size_t i = 0; i < b.size(); ++i)
    if (!gone[i]) order.push_back(static_cast<int>(i));
  reorder_bodies(order);
}

std::vector<int> Simulation::Impl::listed_rows() const {
  if (!pending_new_to_old.empty()) {  // bodies added after a removal or reorder have no row
    std::vector<int> map = pending_new_to_old;
    map.resize(e.size(), -1);
    return map;
  }
  std::vector<int> map(e.size());
  const int known = static_cast<int>(nl.offset.empty() ? 0 : nl.offset.size() - 1);
  for (int i = 0; i < static_cast<int>(e.size()); ++i) map[i] = i < known ? i : -1;
  return map;
}

void Simulation::Impl::reorder_bodies(const std::vector<int>& order) {
  std::vector<int> elements;  // old element indices in the new order
  elements.reserve(e.size());
  for (int i : order)
    for (int k = body_first[i], last = body_end(i); k < last; ++k) elements.push_back(k);
  const std::vector<int> rows = listed_rows();
  for (auto* v : {&b.shape, &b.material}) permute(*v, order);
  for (auto* v : {&b.x, &b.v, &b.omega, &b.L, &b.inertia, &b.force, &b.torque, &b.impulse, &b.shift}) permute(*v, order);
  permute(b.id, order);
  permute(b.q, order);
  permute(b.mass, order);
  permute(b.scale, order);
  permute(e.x, elements);
  permute(e.r, elements);
  permute(e_local, elements);
  permute(plane_history, elements, planes.size());
  permute(plane_active, elements, planes.size());
  permute(mesh_memory, elements);
  permute(mesh_candidates, elements);
  e.body.resize(elements.size());
  body_first.resize(order.size());
  for (std::size_t i = 0, k = 0; i < order.size(); ++i) {
    body_first[i] = static_cast<int>(k);
    for (std::size_t n = sc.shapes[b.shape[i]].spheres.size(); n > 0; --n) e.body[k++] = static_cast<int>(i);
  }
  pending_new_to_old.resize(elements.size());
  for (std::size_t k = 0; k < elements.size(); ++k) pending_new_to_old[k] = rows[elements[k]];
  rebuild_needed = true;
  bodies_changed = true;
  derived_stale = true;
}

void Simulation::Impl::sort_bodies_spatially() {
  const std::size_t nb = b.size();
  if (nb < kSortMin) return;
  Eigen::AlignedBox3d box;
  for (const auto& x : b.x) box.extend(x);
  const double h = std::max(2.0 * rmax, 1e-9 * std::max(1.0, box.sizes().maxCoeff()));
  const Eigen::Array3d n = (box.sizes() / h).array().floor() + 1.0;
  std::vector<std::pair<double, int>> key(nb);  // cell index (exact in a double up to 2⁵³ cells)
  for (std::size_t i = 0; i < nb; ++i) {
    const Eigen::Array3d c = ((b.x[i] - box.min()) / h).array().floor().min(n - 1.0);
    key[i] = {(c.z() * n.y() + c.y()) * n.x() + c.x(), static_cast<int>(i)};
  }
  std::sort(key.begin(), key.end());
  std::vector<int> order(nb);
  bool same = true;
  for (std::size_t i = 0; i < nb; ++i) same &= (order[i] = key[i].second) == static_cast<int>(i);
  if (!same) reorder_bodies(order);
}

void Simulation::Impl::rebuild() {
  const int team = e.size() > kParallelMin ? team_size(omp_get_max_threads()) : 1;
  nl.build(e.x, e.r, e.body, reach, listed_rows(), team);
  pending_new_to_old.clear();
  // Mesh candidates: triangles within r + reach of each element.
  update_wall_motion();  // the meshes where they are now
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    mesh_ref_disp[m] = mesh_disp[m];
    mesh_ref_angle[m] = sc.walls[meshes[m].wall].motion.spin.angle_at(t);
  }
#pragma omp parallel num_threads(team)
  {
    std::vector<int> tris;
#pragma omp for schedule(dynamic, 256)
    for (int i = 0; i < static_cast<int>(e.size()); ++i) {
      auto& cand = mesh_candidates[i];
      cand.clear();
      for (std::size_t m = 0; m < meshes.size(); ++m) {
        const Eigen::Vector3d p = to_mesh_rest(m, e.x[i]);
        const TriMesh& mesh = sc.walls[meshes[m].wall].mesh;
        meshes[m].grid.query(p, e.r[i] + reach, tris);
        for (int f : tris)
          if ((closest_point_on_triangle(mesh, f, p).point - p).norm() < e.r[i] + reach)
            cand.push_back(candidate_key(m, f));
      }
    }
  }
  build_plane_candidates();
  list_wall_elements();
  build_domain_margin = HUGE_VAL;
  if (sc.domain)
    for (const Eigen::Vector3d& x : b.x)
      build_domain_margin = std::min(
          {build_domain_margin, (x - sc.domain->min()).minCoeff(), (sc.domain->max() - x).minCoeff()});
  ++stats.neighbour_builds;
  rebuild_needed = false;
  max_disp2 = 0.0;
}

bool Simulation::Impl::needs_rebuild() const {
  if (rebuild_needed) return true;
  if (max_disp2 > 0.25 * skin * skin) return true;  // an element moved more than skin/2
  return walls_moved_since_build(t);
}

/// A wall that at time `at` has moved half a skin since the build (its candidates were
/// found at its old place).
bool Simulation::Impl::walls_moved_since_build(double at) const {
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const Motion& mo = sc.walls[meshes[m].wall].motion;
    // A turning mesh: its farthest point moved by the chord 2 r sin(Δθ/2) on top of u.
    const double turn = mo.spin.active() ? 2.0 * mesh_spin_radius[m] *
                                               std::abs(std::sin(0.5 * (mo.spin.angle_at(at) - mesh_ref_angle[m])))
                                         : 0.0;
    if ((mo.displacement(at) - mesh_ref_disp[m]).norm() + turn > 0.5 * skin) return true;
  }
  for (std::size_t p = 0; p < planes.size(); ++p)
    if ((sc.walls[planes[p].wall].motion.displacement(at) - plane_ref_disp[p]).norm() > 0.5 * skin) return true;
  return false;
}

bool Simulation::Impl::drift_in_force_pass() const {
  if (!fuse_allowed || derived_stale || rebuild_needed || !general_bodies.empty() || nl.ref_x.size() != e.size()) return false;
  // The bound with room for rounding (it and the drift round differently).
  const double bound = next_drift_bound * (1.0 + 1e-6) + 1e-6 * skin;
  // No element passes skin/2 from where it was at the build: the drift's own test
  // (needs_rebuild) would then not rebuild either.
  if (!((std::sqrt(max_disp2) + bound) * (1.0 + 1e-9) < 0.5 * skin)) return false;
  // Nobody leaves the domain (a body is within its displacement since the build of where
  // it was then).
  if (!(build_domain_margin - std::sqrt(max_disp2) > bound)) return false;
  const double at = t + dt;
  for (std::size_t f = 0; f < factories.size(); ++f)
    if (!factory_idle(f, at, step_index + 1)) return false;
  if (walls_moved_since_build(at)) return false;
  const int ne = static_cast<int>(e.size());
  const int threads = e.size() > kParallelMin ? omp_get_max_threads() : 1;
  return part.threads == threads && part.build == stats.neighbour_builds && part.first.back() == ne &&
         part.own_end.size() == static_cast<std::size_t>(threads);
}

void Simulation::Impl::remove_escaped() {
  if (!sc.domain) return;
  std::vector<char> gone(b.size(), 0);
  long n = 0;
  for (std::size_t i = 0; i < b.size(); ++i)
    if (!sc.domain->contains(b.x[i])) gone[i] = 1, ++n;
  if (n == 0) return;
  stats.lost += n;
  remove_bodies(gone);
}

double Simulation::Impl::energy_scale() const {
  double m = 0.0, v2 = 0.0;
  for (double x : b.mass) m += x;
  for (const auto& p : sc.particles) v2 = std::max(v2, p.velocity.squaredNorm());
  for (const auto& f : sc.factories) v2 = std::max(v2, f.velocity.squaredNorm());
  double spin_extent = -1.0;  // bounds any spinning wall point's radius here; found only if a wall spins
  for (const auto& w : sc.walls) {
    double vw = w.motion.kind == Motion::Kind::translate ? w.motion.velocity.norm()
                                                         : 2 * std::numbers::pi * w.motion.frequency * w.motion.amplitude;
    if (w.motion.spin.active() && spin_extent < 0.0) spin_extent = scene_extent(sc).sizes().norm();
    for (const auto& row : w.motion.spin.rate) vw = std::max(vw, std::abs(row[1]) * spin_extent);
    v2 = std::max(v2, vw * vw);
  }
  return m * (sc.gravity.norm() * 10.0 * rmax + v2) + static_cast<double>(b.size()) * adhesion_work;
}

void Simulation::Impl::check_energy_surge() {
  double& oldest = kinetic_history[step_index % kSurgeWindow];
  if (kinetic_now > kSurgeFactor * oldest && kinetic_now > kSurgeFactor * energy_scale())
    throw Error(fmt::format("dem: blow-up at t = {:.6g} s: kinetic energy jumped from {:.3g} J to {:.3g} J within {} "
                            "steps; the time step {:.3g} s is probably too large for the stiffness",
                            t, oldest, kinetic_now, kSurgeWindow, dt));
  oldest = kinetic_now;
}

void Simulation::Impl::step() {
  if (drift_in_force_pass()) {  // most steps: the drift is then in the force pass's threads
    t += dt;
    ++step_index;
    bodies_changed = false;
    compute_forces(/*predicted=*/true, /*kick=*/0.5 * dt, /*drift=*/true);
    ++fused_steps;
  } else {
    kick_and_drift();
    t += dt;
    ++step_index;
    remove_escaped();
    run_factories();
    if (needs_rebuild()) {
      // After insertions (a factory places bodies at random) and every kSortEvery builds.
      if (bodies_changed || stats.neighbour_builds % kSortEvery == 0) sort_bodies_spatially();
      rebuild();
    }
    // Bodies inserted or removed this step invalidate the velocities predicted in the drift.
    compute_forces(/*predicted=*/!bodies_changed, /*kick=*/0.5 * dt);  // and the final half kick
  }
  ++stats.steps;
  stats.element_steps += static_cast<double>(e.size());
  if (tuner.fewer()) ++stats.steps_on_fewer_threads;
  check_energy_surge();
}

// ---- Simulation ----------------------------------------------------------------------
Simulation::Simulation(Scenario scenario) : impl_(std::make_unique<Impl>()) {
  impl_->sc = std::move(scenario);
  impl_->setup();
}
Simulation::~Simulation() = default;

void Simulation::step() {
  const auto t0 = std::chrono::steady_clock::now();
  impl_->step();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  impl_->stats.wall_seconds += seconds;
  impl_->tuner.record(seconds);
}

void Simulation::set_threads_in_use(int n) { impl_->tuner.fixed = std::max(0, n); }
void Simulation::set_drift_in_force_pass(bool allowed) { impl_->fuse_allowed = allowed; }
long Simulation::steps_drifted_in_force_pass() const { return impl_->fused_steps; }

void Simulation::run_until(double t_end, const std::function<void()>& after_step) {
  while (impl_->t < t_end - 0.5 * impl_->dt) {
    step();
    if (after_step) after_step();
  }
}

double Simulation::time() const { return impl_->t; }
double Simulation::dt() const { return impl_->dt; }
const Scenario& Simulation::scenario() const { return impl_->sc; }
const BodyState& Simulation::bodies() const { return impl_->b; }
const ElementState& Simulation::elements() const { return impl_->e; }
const RunStats& Simulation::stats() const { return impl_->stats; }
std::size_t Simulation::contact_count() const { return impl_->contacts; }
std::size_t Simulation::neighbour_pairs() const { return impl_->nl.pairs(); }

bool Simulation::factories_done() const {
  const auto& sc = impl_->sc;
  for (std::size_t f = 0; f < sc.factories.size(); ++f) {
    const Factory& fd = sc.factories[f];
    const auto& st = impl_->factories[f];
    if (fd.count_mode()) {
      if (st.inserted < fd.count) return false;
    } else {
      if (st.mass + impl_->next_body_mass(f) <= fd.total_mass * (1 + 1e-9)) return false;
    }
  }
  return true;
}

double Simulation::factory_mass(int f) const { return impl_->factories.at(f).mass; }
long Simulation::factory_count(int f) const { return impl_->factories.at(f).inserted; }
void Simulation::set_wall_motion(int w, const Motion& motion) {
  Impl& m = *impl_;
  if (w < 0 || w >= static_cast<int>(m.sc.walls.size())) throw Error(fmt::format("set_wall_motion: no wall {}", w));
  const Eigen::Isometry3d now = m.sc.walls[w].motion.pose(m.t), next = motion.pose(m.t);
  const double size = std::max(1.0, m.sc.walls[w].motion.spin.pivot.norm() + motion.spin.pivot.norm());
  if (!(now.linear() - next.linear()).isZero(1e-12) || (now.translation() - next.translation()).norm() > 1e-12 * size)
    throw Error(fmt::format("set_wall_motion: the new motion of wall {} moves it at t = {} s", w, m.t));
  const Motion before = m.sc.walls[w].motion;
  m.sc.walls[w].motion = motion;
  try {
    m.sc.check();
  } catch (...) {
    m.sc.walls[w].motion = before;
    throw;
  }
  for (std::size_t k = 0; k < m.meshes.size(); ++k)
    if (m.meshes[k].wall == w) m.mesh_spin_radius[k] = spin_radius(m.sc.walls[w]);
  m.rebuild_needed = true;  // the candidates' reference pose is the new motion's
}

Eigen::Vector3d Simulation::wall_displacement(int w) const { return impl_->sc.walls[w].motion.displacement(impl_->t); }

int Simulation::add_particle(const Particle& p) {
  const int i = impl_->append_body(p);
  impl_->rebuild();
  impl_->compute_forces();
  return i;
}

Eigen::Vector3d Simulation::total_force(int i) const {
  return impl_->b.force.at(i) + impl_->b.impulse.at(i) / impl_->dt;
}
double Simulation::kinetic_energy() const {
  const auto& b = impl_->b;
  double k = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) k += impl_->body_kinetic_energy(i);
  return k;
}

Eigen::Vector3d Simulation::angular_momentum() const {
  const auto& b = impl_->b;
  Eigen::Vector3d L = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < b.size(); ++i) L += b.L[i] + b.mass[i] * b.x[i].cross(b.v[i]);
  return L;
}

}  // namespace pb::dem
