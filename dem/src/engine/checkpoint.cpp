// Checkpoints: every piece of state a bit-for-bit resume needs, in one list for both
// directions (archive_state), written atomically. A file is trusted only after its checksum,
// its scenario's fingerprint and every index and size in it have been checked: a damaged or
// foreign checkpoint is a one-line error, never an allocation the file cannot back or an
// index past an array.
#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <span>
#include <sstream>

#include "engine_state.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"

namespace pb::dem {

namespace {

constexpr char kMagic[8] = {'P', 'B', 'D', 'E', 'M', 'C', 'K', '9'};

/// The fixed part after the magic: what the payload must hash to, and whose it is.
struct Header {
  std::uint64_t payload_bytes = 0;
  std::uint64_t payload_hash = 0;   ///< FNV-1a of the payload
  std::uint64_t scenario_hash = 0;  ///< scenario_fingerprint of the scenario that wrote it
  std::int32_t threads = 0;         ///< OpenMP team size of the run that wrote it
  std::int32_t reserved = 0;
};
constexpr std::size_t kHeaderBytes = sizeof(kMagic) + sizeof(Header);

/// 64-bit FNV-1a: a checksum against damage, not a cryptographic hash.
struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ c[k]) * 1099511628211ull;
  }
  template <class T>
  void add(const T& v) {
    static_assert(std::is_arithmetic_v<T>);
    bytes(&v, sizeof v);
  }
  void add(const Eigen::Vector3d& v) { add(v.x()), add(v.y()), add(v.z()); }
  void add(const std::string& s) { add(s.size()), bytes(s.data(), s.size()); }
};

/// Everything of a scenario that defines its state's meaning: materials and pair laws,
/// shapes, walls and their motion, factories, the initial bodies, gravity, the time step.
/// Not its duration or outputs, which a resumed run may change.
std::uint64_t scenario_fingerprint(const Scenario& s) {
  Fnv1a f;
  f.add(s.seed), f.add(s.gravity), f.add(s.time_step), f.add(s.rayleigh_fraction), f.add(s.substep_normal);
  f.add(s.sphere_orientation);
  const int nm = static_cast<int>(s.materials.size());
  f.add(nm);
  for (int a = 0; a < nm; ++a) {
    const Material& m = s.materials.material(a);
    f.add(m.name), f.add(m.density), f.add(m.shear_modulus), f.add(m.poisson);
    for (int c = 0; c < nm; ++c) {
      const Interaction& in = s.materials.interaction(a, c);
      f.add(s.materials.has_pair(a, c)), f.add(in.restitution), f.add(in.friction), f.add(in.rolling_friction),
          f.add(in.surface_energy);
    }
  }
  f.add(s.shapes.size());
  for (const Shape& sh : s.shapes) {
    f.add(sh.spheres.size());
    for (const Sphere& sp : sh.spheres) f.add(sp.centre), f.add(sp.radius);
  }
  f.add(s.walls.size());
  for (const Wall& w : s.walls) {
    f.add(static_cast<int>(w.kind)), f.add(w.material), f.add(w.point), f.add(w.normal), f.add(w.radius);
    f.add(w.min), f.add(w.max), f.add(w.mesh.vertices.size()), f.add(w.mesh.faces.size());
    for (const auto& v : w.mesh.vertices) f.add(v);
    for (const auto& t : w.mesh.faces) f.add(t[0]), f.add(t[1]), f.add(t[2]);
    const Motion& mo = w.motion;
    f.add(static_cast<int>(mo.kind)), f.add(mo.velocity), f.add(mo.amplitude), f.add(mo.frequency), f.add(mo.axis),
        f.add(mo.start);
    f.add(mo.spin.axis), f.add(mo.spin.pivot), f.add(mo.spin.rate.size());
    for (const auto& [time, w] : mo.spin.rate) f.add(time), f.add(w);
  }
  f.add(s.factories.size());
  for (const Factory& fa : s.factories) {
    f.add(fa.shape), f.add(fa.material), f.add(fa.count), f.add(fa.mass_rate), f.add(fa.total_mass);
    f.add(fa.region_min), f.add(fa.region_max), f.add(fa.velocity), f.add(fa.start);
  }
  f.add(s.particles.size());
  for (const Particle& p : s.particles) {
    f.add(p.shape), f.add(p.material), f.add(p.position), f.add(p.velocity), f.add(p.angular_velocity);
    f.add(p.orientation.w()), f.add(p.orientation.x()), f.add(p.orientation.y()), f.add(p.orientation.z());
  }
  f.add(s.domain.has_value());
  if (s.domain) f.add(Eigen::Vector3d(s.domain->min())), f.add(Eigen::Vector3d(s.domain->max()));
  return f.h;
}

/// Binary archive writer/reader with one interface, so save and load list the state once.
struct OutArchive {
  std::string& out;
  template <class T>
  void scalar(const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    scalar<std::uint64_t>(v.size());
    if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
  template <class T>
  void nested(const std::vector<std::vector<T>>& v) {
    scalar<std::uint64_t>(v.size());
    for (const auto& x : v) vec(x);
  }
  void text(const std::string& s) {
    scalar<std::uint64_t>(s.size());
    out.append(s);
  }
};

/// Reads from the verified payload; no count may claim more bytes than are left in it.
struct InArchive {
  std::span<const char> in;
  const std::string& file;
  std::size_t at = 0;
  [[noreturn]] void corrupt() const {
    throw Error(fmt::format("dem: checkpoint '{}' is corrupt (a size at byte {} runs past the end)", file, at));
  }
  void take(void* dst, std::size_t n) {
    if (n > in.size() - at) corrupt();
    if (n) std::memcpy(dst, in.data() + at, n);
    at += n;
  }
  std::size_t count(std::size_t element_bytes) {
    std::uint64_t n = 0;
    take(&n, sizeof n);
    if (n > (in.size() - at) / std::max<std::size_t>(1, element_bytes)) corrupt();
    return static_cast<std::size_t>(n);
  }
  template <class T>
  void scalar(T& v) {
    take(&v, sizeof(T));
  }
  template <class T>
  void vec(std::vector<T>& v) {
    v.resize(count(sizeof(T)));
    take(v.data(), sizeof(T) * v.size());
  }
  template <class T>
  void nested(std::vector<std::vector<T>>& v) {
    v.resize(count(sizeof(std::uint64_t)));  // each inner vector has at least its count
    for (auto& x : v) vec(x);
  }
  void text(std::string& s) {
    s.resize(count(1));
    take(s.data(), s.size());
  }
};

/// Every piece of state a bit-for-bit resume needs, in one list for both directions.
template <class Archive, class State>
void archive_state(Archive& ar, State& m, std::string& rng_text) {
  ar.scalar(m.t);
  ar.scalar(m.step_index);
  ar.scalar(m.stats);
  ar.scalar(m.next_id);
  ar.scalar(m.rebuild_needed);
  auto& b = m.b;
  ar.vec(b.id), ar.vec(b.shape), ar.vec(b.material), ar.vec(b.x), ar.vec(b.v), ar.vec(b.omega);
  ar.vec(b.L), ar.vec(b.q), ar.vec(b.mass), ar.vec(b.inertia), ar.vec(b.scale), ar.vec(b.force), ar.vec(b.torque);
  ar.vec(b.impulse), ar.vec(b.shift);
  ar.vec(m.e.body), ar.vec(m.e.x), ar.vec(m.e.r), ar.vec(m.e_local), ar.vec(m.body_first);
  ar.vec(m.nl.offset), ar.vec(m.nl.j), ar.vec(m.nl.history), ar.vec(m.nl.active), ar.vec(m.nl.ref_x);
  ar.vec(m.plane_history);
  ar.vec(m.plane_active);
  ar.nested(m.mesh_candidates);
  ar.nested(m.mesh_memory);
  ar.vec(m.mesh_ref_disp), ar.vec(m.mesh_ref_angle);
  ar.vec(m.plane_cand_offset), ar.vec(m.plane_cand), ar.vec(m.plane_ref_disp);
  ar.vec(m.factories);
  ar.text(rng_text);
  ar.scalar(m.contacts);
  ar.scalar(m.kinetic_history);
  // The threads' shares, as made at the last neighbour build: the force sums' order. A
  // resume that recomputed them from the current contacts would sum in another order.
  ar.scalar(m.part.threads), ar.scalar(m.part.build);
  ar.vec(m.part.first), ar.vec(m.part.written_end), ar.vec(m.part.drift_first);
}

/// A CSR row-offset array: size rows + 1, from 0, non-decreasing, ending at `total`.
bool valid_offsets(const std::vector<int>& off, std::size_t rows, std::size_t total) {
  if (off.size() != rows + 1 || off.front() != 0 || static_cast<std::size_t>(off.back()) != total) return false;
  for (std::size_t k = 0; k < rows; ++k)
    if (off[k + 1] < off[k]) return false;
  return true;
}

template <class T>
bool all_in(const std::vector<T>& v, long lo, long hi) {  // lo <= x < hi
  for (const T& x : v)
    if (x < lo || x >= hi) return false;
  return true;
}

/// The first thing in a loaded state that does not fit the scenario or itself, or "".
template <class State>  // Simulation::Impl, which is private to Simulation
std::string inconsistency(const State& m) {
  const auto& b = m.b;
  const std::size_t nb = b.id.size(), ne = m.e.body.size();
  for (std::size_t n : {b.shape.size(), b.material.size(), b.x.size(), b.v.size(), b.omega.size(), b.L.size(), b.q.size(),
                        b.mass.size(), b.inertia.size(), b.scale.size(), b.force.size(), b.torque.size(),
                        b.impulse.size(), b.shift.size(), m.body_first.size()})
    if (n != nb) return "body arrays of different lengths";
  for (std::size_t n : {m.e.x.size(), m.e.r.size(), m.e_local.size(), m.mesh_candidates.size(), m.mesh_memory.size()})
    if (n != ne) return "element arrays of different lengths";
  if (!all_in(b.shape, 0, static_cast<long>(m.sc.shapes.size()))) return "a body's shape is not in the scenario";
  if (!all_in(b.material, 0, static_cast<long>(m.sc.materials.size()))) return "a body's material is not in the scenario";
  for (std::size_t i = 0; i < nb; ++i)
    if (!(b.mass[i] > 0.0) || !(b.scale[i] > 0.0) || !std::isfinite(b.scale[i])) return "a body without a positive mass or size";
  // Elements: each body's, contiguous and as many as its shape has, in body order.
  std::size_t k = 0;
  for (std::size_t i = 0; i < nb; ++i) {
    const std::size_t n = m.sc.shapes[b.shape[i]].spheres.size();
    if (static_cast<std::size_t>(m.body_first[i]) != k || k + n > ne) return "a body's elements are not where it says";
    for (std::size_t s = 0; s < n; ++s, ++k)
      if (static_cast<std::size_t>(m.e.body[k]) != i || static_cast<std::size_t>(m.e_local[k]) != s)
        return "an element's body is not the body listing it";
      else if (m.e.r[k] != m.sc.shapes[b.shape[i]].spheres[s].radius * b.scale[i])
        return "an element's radius is not its shape's";
  }
  if (k != ne) return "elements that belong to no body";
  // Neighbour list: rows i list partners j > i, sorted.
  if (!valid_offsets(m.nl.offset, ne, m.nl.j.size())) return "the neighbour list's row offsets";
  if (m.nl.history.size() != m.nl.j.size() || m.nl.active.size() != m.nl.j.size()) return "the neighbour list's pair arrays";
  if (!m.nl.ref_x.empty() && m.nl.ref_x.size() != ne) return "the neighbour list's reference positions";
  for (std::size_t i = 0; i < ne; ++i)
    for (int q = m.nl.offset[i]; q < m.nl.offset[i + 1]; ++q)
      if (m.nl.j[q] <= static_cast<int>(i) || static_cast<std::size_t>(m.nl.j[q]) >= ne ||
          (q > m.nl.offset[i] && m.nl.j[q] <= m.nl.j[q - 1]))
        return "a neighbour-list partner out of range";
  // Walls.
  const std::size_t np = m.planes.size(), nmesh = m.meshes.size();
  if (m.plane_history.size() != ne * np || m.plane_active.size() != ne * np) return "the plane contact arrays";
  if (!valid_offsets(m.plane_cand_offset, ne, m.plane_cand.size()) || !all_in(m.plane_cand, 0, static_cast<long>(np)))
    return "the plane candidate lists";
  if (m.plane_ref_disp.size() != np || m.mesh_ref_disp.size() != nmesh || m.mesh_ref_angle.size() != nmesh) return "the wall reference displacements";
  auto triangles = [&](std::size_t mesh) { return static_cast<long>(m.sc.walls[m.meshes[mesh].wall].mesh.faces.size()); };
  for (const auto& row : m.mesh_candidates)
    for (int key : row)
      if (key < 0 || static_cast<std::size_t>(candidate_mesh(key)) >= nmesh ||
          candidate_triangle(key) >= triangles(candidate_mesh(key)))
        return "a mesh candidate triangle out of range";
  for (const auto& row : m.mesh_memory)
    for (const auto& mem : row)
      if (mem.key < 0 || static_cast<std::size_t>(memory_mesh(mem.key)) >= nmesh ||
          memory_triangle(mem.key) >= triangles(memory_mesh(mem.key)))
        return "a mesh contact's triangle out of range";
  if (m.factories.size() != m.sc.factories.size()) return "the factory count";
  // Thread shares (none, or a complete partition of these elements and bodies).
  const auto& p = m.part;
  if (p.threads < 0 || p.threads > 4096) return "the thread count of the shares";
  if (p.threads > 0) {
    if (p.first.size() != static_cast<std::size_t>(p.threads) + 1 || p.written_end.size() != static_cast<std::size_t>(p.threads) ||
        p.drift_first.size() != static_cast<std::size_t>(p.threads) + 1)
      return "the thread shares' sizes";
    for (int t = 0; t < p.threads; ++t)
      if (p.first[t] < 0 || p.first[t] > p.first[t + 1] || p.written_end[t] < p.first[t + 1] ||
          static_cast<std::size_t>(p.written_end[t]) > ne || p.drift_first[t] < 0 || p.drift_first[t] > p.drift_first[t + 1])
        return "the thread shares' bounds";
    if (p.first[0] != 0 || p.drift_first[0] != 0 || static_cast<std::size_t>(p.first.back()) > ne ||
        static_cast<std::size_t>(p.drift_first.back()) > nb)
      return "the thread shares' ends";
  }
  if (m.contacts > 64 * (ne + 1)) return "the contact count";
  return "";
}

Header read_header(std::istream& is, const std::string& file) {
  char magic[8];
  is.read(magic, 8);
  if (!is || std::memcmp(magic, kMagic, 8) != 0)
    throw Error(fmt::format("dem: '{}' is not a powderbench checkpoint (or from another version)", file));
  Header h;
  is.read(reinterpret_cast<char*>(&h), sizeof h);
  if (!is) throw Error(fmt::format("dem: checkpoint '{}' is truncated (in its header)", file));
  return h;
}

}  // namespace

void Simulation::save_checkpoint(const std::filesystem::path& path) const {
  const Impl& m = *impl_;
  std::ostringstream rng;
  rng << m.rng;
  std::string rng_text = rng.str(), payload;
  OutArchive ar{payload};
  archive_state(ar, m, rng_text);
  Fnv1a hash;
  hash.bytes(payload.data(), payload.size());
  Header h;
  h.payload_bytes = payload.size();
  h.payload_hash = hash.h;
  h.scenario_hash = scenario_fingerprint(m.sc);
  h.threads = omp_get_max_threads();
  write_file_atomic(path, [&](std::ostream& os) {
    os.write(kMagic, 8);
    os.write(reinterpret_cast<const char*>(&h), sizeof h);
    os.write(payload.data(), static_cast<std::streamsize>(payload.size()));
  });
}

int checkpoint_threads(const std::filesystem::path& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw Error(fmt::format("dem: cannot read checkpoint '{}'", path.string()));
  return read_header(is, path.string()).threads;
}

void choose_resume_threads(const std::filesystem::path& checkpoint, int requested, const std::string& who) {
  const int recorded = checkpoint_threads(checkpoint);
  if (recorded <= 0) return;
  if (requested <= 0) {
    if (recorded != omp_get_max_threads())
      log::info("{}: resuming on {} thread(s), as the checkpoint was written (bit for bit with the uninterrupted run)", who,
                recorded);
    omp_set_num_threads(recorded);
  } else if (requested != recorded) {
    log::warn("{}: resuming on {} thread(s), but the checkpoint was written on {}: the run goes on, but not bit for bit "
              "with the uninterrupted run (leave out --threads to resume on {})",
              who, requested, recorded, recorded);
  }
}

void Simulation::load_checkpoint(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream is(path, std::ios::binary);
  if (!is) throw Error(fmt::format("dem: cannot read checkpoint '{}'", file));
  const Header h = read_header(is, file);
  is.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(is.tellg());
  if (size < kHeaderBytes || h.payload_bytes != size - kHeaderBytes)
    throw Error(fmt::format("dem: checkpoint '{}' is truncated or has bytes appended ({} bytes, its header says {})", file,
                            size, h.payload_bytes + kHeaderBytes));
  std::string payload(static_cast<std::size_t>(h.payload_bytes), '\0');
  is.seekg(static_cast<std::streamoff>(kHeaderBytes));
  is.read(payload.data(), static_cast<std::streamsize>(payload.size()));
  if (!is) throw Error(fmt::format("dem: cannot read checkpoint '{}'", file));
  Fnv1a hash;
  hash.bytes(payload.data(), payload.size());
  if (hash.h != h.payload_hash) throw Error(fmt::format("dem: checkpoint '{}' is damaged (its checksum does not match)", file));
  Impl& m = *impl_;
  if (h.scenario_hash != scenario_fingerprint(m.sc))
    throw Error(fmt::format("dem: checkpoint '{}' was written by another scenario (its materials, shapes, walls, factories "
                            "or initial bodies differ from this one's)",
                            file));
  InArchive ar{payload, file};
  std::string rng_text;
  archive_state(ar, m, rng_text);
  if (ar.at != payload.size()) ar.corrupt();
  std::istringstream rng(rng_text);
  rng >> m.rng;
  if (!rng) throw Error(fmt::format("dem: checkpoint '{}' is corrupt (its random-number state)", file));
  if (const std::string what = inconsistency(m); !what.empty())
    throw Error(fmt::format("dem: checkpoint '{}' does not fit this scenario ({})", file, what));
  m.pending_new_to_old.clear();
  m.list_wall_elements();
  m.own_rows();
  m.next_drift_bound = HUGE_VAL;  // not saved: steps after a load drift on their own until
  m.build_domain_margin = -HUGE_VAL;  // the next kick and neighbour build make these again
  m.fused_steps = 0;
  m.derived_stale = true;
}

}  // namespace pb::dem
