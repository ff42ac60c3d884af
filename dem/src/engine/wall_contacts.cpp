// Particle–wall contacts: planes and cylinders (analytic) and triangle meshes (faces, edges
// and vertices), through the wall kernel; and the walls each element may reach, found at
// each neighbour-list build.
#include <algorithm>

#include "engine_state.hpp"

namespace pb::dem {

/// Planes (and cylinders) within r + reach of each element at this build, as CSR rows;
/// a plane history left in use by an element now out of reach is ended (it cannot be
/// touching: the reach covers the skin and the JKR break distance).
void Simulation::Impl::build_plane_candidates() {
  const int ne = static_cast<int>(e.size());
  plane_ref_disp.resize(planes.size());
  for (std::size_t p = 0; p < planes.size(); ++p) plane_ref_disp[p] = sc.walls[planes[p].wall].motion.displacement(t);
  plane_cand_offset.assign(ne + 1, 0);
  plane_cand.clear();
  Eigen::Vector3d n;
  for (int i = 0; i < ne; ++i) {
    for (std::size_t p = 0; p < planes.size(); ++p) {
      const std::size_t slot = i * planes.size() + p;
      if (planes[p].gap(e.x[i], planes[p].point + plane_ref_disp[p], n) < e.r[i] + reach) {
        plane_cand.push_back(static_cast<int>(p));
      } else if (plane_active[slot]) {
        plane_history[slot] = ContactHistory{};
        plane_active[slot] = 0;
      }
    }
    plane_cand_offset[i + 1] = static_cast<int>(plane_cand.size());
  }
}

/// Elements with a wall within reach at the last build, or a mesh contact memory: the
/// only ones the wall loop visits (in a bed, most elements touch no wall).
void Simulation::Impl::list_wall_elements() {
  wall_elements.clear();
  for (int i = 0; i < static_cast<int>(e.size()); ++i)
    if (plane_cand_offset[i + 1] > plane_cand_offset[i] || !mesh_candidates[i].empty() || !mesh_memory[i].empty())
      wall_elements.push_back(i);
}

/// Adds element i's contact with a wall (moving at wall_v at the contact point, spinning at
/// wall_w) to the waiting lanes. The callers have left out
/// contacts that are apart (for JKR: apart and not bonded).
void Simulation::Impl::add_wall_lane(WallLanes& w, int i, const Eigen::Vector3d& normal, double gap, const Eigen::Vector3d& wall_v,
                                     const Eigen::Vector3d& wall_w, const PairLaw& law, const ContactHistory& h,
                                     long tag, bool ongoing) const {
  PairBatch& pb = *w.pb;
  const int n = w.n++;
  if (law.gamma > 0.0) {
    pb.mark_jkr_lane(n, w.cohesive, h.bonded, jkr_start(h, xr[i].r, law.E_star, law.gamma, [&] { return xr[i].r - gap; }));
  } else {
    pb.mark_hertz_lane(n, w.cohesive);
  }
  w.history[n] = h;
  const Eigen::Vector3d& xi = h.xi;
  const ElementKin& ki = kin[i];
  w.lane_i[n] = i;
  w.tag[n] = tag;
  pb.dx[n] = normal.x(), pb.dy[n] = normal.y(), pb.dz[n] = normal.z();
  pb.ri[n] = xr[i].r, pb.rj[n] = gap, pb.mi[n] = ki.m;
  const Eigen::Vector3d dv = ki.v - wall_v;
  pb.dvx[n] = dv.x(), pb.dvy[n] = dv.y(), pb.dvz[n] = dv.z();
  pb.wix[n] = ki.w.x(), pb.wiy[n] = ki.w.y(), pb.wiz[n] = ki.w.z();
  pb.xix[n] = xi.x(), pb.xiy[n] = xi.y(), pb.xiz[n] = xi.z();
  pb.wjx[n] = wall_w.x(), pb.wjy[n] = wall_w.y(), pb.wjz[n] = wall_w.z();
  pb.capi[n] = ki.roll_cap;
  if (sc.substep_normal) {
    pb.ei[n] = i;
    pb.ongoing[n] = ongoing, pb.fprev[n] = h.fn_step, pb.steps_left[n] = h.sub_steps_left;
  }
  if (wall_w.squaredNorm() > 0.0) {  // the cap I|ω|/dt taken for the spin relative to the wall
    const double w2 = ki.w.squaredNorm();
    pb.capi[n] = w2 > 0.0 ? ki.roll_cap * std::sqrt((ki.w - wall_w).squaredNorm() / w2) : 0.0;
  }
  if (w.arms) {
    pb.hasi[n] = elem_has_arm[i];
    if (elem_has_arm[i]) pb.aix[n] = elem_arm[i].x(), pb.aiy[n] = elem_arm[i].y(), pb.aiz[n] = elem_arm[i].z();
  }
  pb.E_star[n] = law.E_star, pb.G_star[n] = law.G_star, pb.beta[n] = law.beta, pb.mu[n] = law.mu;
  pb.root_st_over_sn[n] = law.root_st_over_sn, pb.mu_r[n] = law.mu_r, pb.gamma[n] = law.gamma;
}

/// Evaluates the waiting lanes, hands each lane's history (ξ updated) and contact state to
/// done(tag, i, history, touching), and adds the forces and torques to the sums in lane order.
template <class Done>
void Simulation::Impl::flush_wall_lanes(WallLanes& w, Sink& sink, Done&& done) const {
  PairBatch& pb = *w.pb;
  pb.acc = body_accelerations();
  if (hertz_mindlin_wall_batch(pb, w.n, dt, sink.limit, w.arms, w.cohesive, sc.substep_normal) > 0)
    for (int c = 0; c < w.n; ++c)
      if (pb.touching[c] != 0.0) sink.overlap(pb.delta[c], pb.ri[c]);
  for (int c = 0; c < w.n; ++c) {
    const int i = w.lane_i[c];
    const bool touching = pb.touching[c] != 0.0;
    if (w.cohesive && pb.jkr[c] != 0.0) jkr_keep(w.history[c], touching, pb.jkr_root[c]);
    w.history[c].xi = {pb.xix[c], pb.xiy[c], pb.xiz[c]};
    if (sc.substep_normal && touching) {
      w.history[c].fn_step = static_cast<float>(pb.fstep[c]);
      w.history[c].sub_steps_left = static_cast<std::int32_t>(pb.steps_left[c]);
    }
    done(w.tag[c], i, w.history[c], touching);
    if (!touching) continue;
    ++sink.contacts;
    sink.F[i] += Eigen::Vector3d(pb.fx[c], pb.fy[c], pb.fz[c]);
    sink.T[i] += Eigen::Vector3d(pb.tix[c], pb.tiy[c], pb.tiz[c]);
    if (sc.substep_normal && pb.impulse[c] != 0.0)
      sink.impulse(i, Eigen::Vector3d(pb.jx[c], pb.jy[c], pb.jz[c]), Eigen::Vector3d(pb.px[c], pb.py[c], pb.pz[c]));
  }
  w.n = 0;
  w.cohesive = false;
}

/// Plane and cylinder wall contacts of the wall elements in [begin, end), through the wall
/// kernel.
void Simulation::Impl::plane_contacts(int begin, int end, Sink& sink, PairBatch& pb) {
  if (planes.empty()) return;
  WallLanes w(pb, !general_bodies.empty());
  auto done = [&](long slot, int, const ContactHistory& h, bool touching) {
    plane_history[slot] = h;
    plane_active[slot] = touching;
  };
  for (auto it = std::lower_bound(wall_elements.begin(), wall_elements.end(), begin);
       it != wall_elements.end() && *it < end; ++it) {
    const int i = *it;
    const Eigen::Vector3d x(xr[i].x, xr[i].y, xr[i].z);
    for (int q = plane_cand_offset[i]; q < plane_cand_offset[i + 1]; ++q) {
      const int p = plane_cand[q];
      Eigen::Vector3d normal;
      const double gap = planes[p].gap(x, plane_origin[p], normal);
      const double delta = xr[i].r - gap;
      const std::size_t slot = i * planes.size() + p;
      const PairLaw& law = sc.materials.law(elem_material[i], planes[p].material);
      if (contact_apart(delta, law)) {  // touch the history only if it is in use
        if (!plane_active[slot]) continue;
        if (!plane_history[slot].bonded) {
          plane_history[slot] = ContactHistory{};
          plane_active[slot] = 0;
          continue;
        }
      }
      // The wall's material velocity at the contact point x − n gap (v + ω × r; ω = 0 unless it spins).
      const Eigen::Vector3d wall_v = plane_velocity[p] + plane_spin[p].cross(x - gap * normal - plane_pivot[p]);
      add_wall_lane(w, i, normal, gap, wall_v, plane_spin[p], law, plane_history[slot], static_cast<long>(slot),
                    plane_active[slot] != 0);
      if (w.n == PairBatch::kSize) flush_wall_lanes(w, sink, done);
    }
  }
  if (w.n > 0) flush_wall_lanes(w, sink, done);
}

namespace {

bool triangles_share_a_vertex(const TriMesh& mesh, int a, int b) {
  for (int u : mesh.faces[a])
    for (int v : mesh.faces[b])
      if (u == v) return true;
  return false;
}

/// The tangential spring ξ turned into the plane normal to n, its length kept.
Eigen::Vector3d rotated_into_plane(const Eigen::Vector3d& xi, const Eigen::Vector3d& n) {
  const Eigen::Vector3d t = xi - xi.dot(n) * n;
  const double len = t.norm();
  return len > 0.0 ? Eigen::Vector3d(t * (xi.norm() / len)) : t;
}

}  // namespace

/// Triangle-mesh wall contacts of the wall elements in [begin, end): the touched faces,
/// edges and vertices (resolve_mesh_touches), through the wall kernel; each element's
/// contact memory rebuilt from the touching ones.
void Simulation::Impl::mesh_contacts(int begin, int end, Sink& sink, PairBatch& pb, std::vector<MeshTouch>& touches,
                                     std::vector<MeshContactMemory>& old) {
  if (meshes.empty()) return;
  WallLanes w(pb, !general_bodies.empty());
  std::vector<char> inherited;  // per old memory: continued by a touch this step
  std::vector<int> same;        // per touch: the old memory of its own triangle, or −1
  auto done = [&](long key, int i, const ContactHistory& h, bool touching) {
    if (touching) mesh_memory[i].push_back({key, h});
  };
  for (auto it = std::lower_bound(wall_elements.begin(), wall_elements.end(), begin);
       it != wall_elements.end() && *it < end; ++it) {
    const int i = *it;
    if (mesh_candidates[i].empty() && mesh_memory[i].empty()) continue;
    const ElementPos pi = xr[i];
    const Eigen::Vector3d x(pi.x, pi.y, pi.z);
    old.swap(mesh_memory[i]);  // this step's contacts are pushed as they are evaluated
    mesh_memory[i].clear();
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      const Wall& wall = sc.walls[meshes[m].wall];
      const bool turns = mesh_turns[m];
      const Eigen::Vector3d p = to_mesh_rest(m, x);  // found in the mesh's rest frame
      touches.clear();
      for (int key : mesh_candidates[i]) {
        if (static_cast<std::size_t>(candidate_mesh(key)) != m) continue;
        const int f = candidate_triangle(key);
        const ClosestPoint cp = closest_point_on_triangle(wall.mesh, f, p);
        const double dist = (p - cp.point).norm();
        if (dist < pi.r + reach && dist > 0.0) touches.push_back({f, cp, dist});
      }
      resolve_mesh_touches(wall.mesh, p, touches);
      const PairLaw& law = sc.materials.law(elem_material[i], wall.material);
      // A contact that moved to a neighbouring triangle keeps its spring: the memories of
      // this mesh that no touch continues go to touches of triangles sharing a vertex.
      same.assign(touches.size(), -1);
      inherited.assign(old.size(), 0);
      for (std::size_t t = 0; t < touches.size(); ++t)
        for (std::size_t o = 0; o < old.size(); ++o)
          if (old[o].key == memory_key(m, touches[t].triangle)) same[t] = static_cast<int>(o), inherited[o] = 1;
      for (std::size_t t = 0; t < touches.size(); ++t) {
        const MeshTouch& tch = touches[t];
        const long key = memory_key(m, tch.triangle);
        const Eigen::Vector3d n_rest = (p - tch.cp.point) / tch.distance;
        const Eigen::Vector3d n = turns ? Eigen::Vector3d(mesh_rot[m] * n_rest) : n_rest;
        ContactHistory h;
        bool ongoing = same[t] >= 0;  // touching at the last pass (this triangle or a neighbour)
        if (same[t] >= 0) h = old[same[t]].history;
        for (std::size_t o = 0; o < old.size() && same[t] < 0; ++o)
          if (!inherited[o] && memory_mesh(old[o].key) == static_cast<long>(m) &&
              triangles_share_a_vertex(wall.mesh, static_cast<int>(memory_triangle(old[o].key)), tch.triangle)) {
            h = old[o].history;
            h.xi = rotated_into_plane(h.xi, n);
            inherited[o] = 1;
            ongoing = true;
            break;
          }
        const double delta = pi.r - tch.distance;
        if (contact_apart(delta, law) && !h.bonded) continue;
        const Eigen::Vector3d wall_v =
            turns ? Eigen::Vector3d(mesh_velocity[m] + mesh_spin[m].cross(x - tch.distance * n - mesh_pivot[m])) : mesh_velocity[m];
        add_wall_lane(w, i, n, tch.distance, wall_v, mesh_spin[m], law, h, key, ongoing);
        if (w.n == PairBatch::kSize) flush_wall_lanes(w, sink, done);
      }
    }
  }
  if (w.n > 0) flush_wall_lanes(w, sink, done);
}

}  // namespace pb::dem
