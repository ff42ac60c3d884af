// Checkpoints: every piece of state a bit-for-bit resume needs, in one list for both
// directions (archive_state), written atomically.
#include <fmt/format.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "engine_state.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"

namespace pb::dem {

namespace {

constexpr char kMagic[8] = {'P', 'B', 'D', 'E', 'M', 'C', 'K', '4'};

/// Binary archive writer/reader with one interface, so save and load list the state once.
struct OutArchive {
  std::ostream& os;
  template <class T>
  void scalar(const T& v) {
    os.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    scalar<std::uint64_t>(v.size());
    if (!v.empty()) os.write(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
  template <class T>
  void nested(const std::vector<std::vector<T>>& v) {
    scalar<std::uint64_t>(v.size());
    for (const auto& x : v) vec(x);
  }
  void text(const std::string& s) {
    scalar<std::uint64_t>(s.size());
    os.write(s.data(), s.size());
  }
};

struct InArchive {
  std::istream& is;
  void check(std::uint64_t n) {
    if (!is || n > (1ull << 34)) throw Error("dem: checkpoint is truncated or corrupt");
  }
  template <class T>
  void scalar(T& v) {
    is.read(reinterpret_cast<char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    scalar(n);
    check(n);
    v.resize(n);
    if (n) is.read(reinterpret_cast<char*>(v.data()), sizeof(T) * n);
  }
  template <class T>
  void nested(std::vector<std::vector<T>>& v) {
    std::uint64_t n = 0;
    scalar(n);
    check(n);
    v.resize(n);
    for (auto& x : v) vec(x);
  }
  void text(std::string& s) {
    std::uint64_t n = 0;
    scalar(n);
    check(n);
    s.resize(n);
    is.read(s.data(), n);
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
  ar.vec(b.L), ar.vec(b.q), ar.vec(b.mass), ar.vec(b.inertia), ar.vec(b.force), ar.vec(b.torque);
  ar.vec(m.e.body), ar.vec(m.e.x), ar.vec(m.e.r), ar.vec(m.e_local), ar.vec(m.body_first);
  ar.vec(m.nl.offset), ar.vec(m.nl.j), ar.vec(m.nl.history), ar.vec(m.nl.active), ar.vec(m.nl.ref_x);
  ar.vec(m.plane_history);
  ar.vec(m.plane_active);
  ar.nested(m.mesh_candidates);
  ar.nested(m.mesh_memory);
  ar.vec(m.mesh_ref_disp);
  ar.vec(m.plane_cand_offset), ar.vec(m.plane_cand), ar.vec(m.plane_ref_disp);
  ar.vec(m.factories);
  ar.text(rng_text);
  ar.scalar(m.contacts);
}

}  // namespace

void Simulation::save_checkpoint(const std::filesystem::path& path) const {
  const Impl& m = *impl_;
  std::ostringstream rng;
  rng << m.rng;
  std::string rng_text = rng.str();
  write_file_atomic(path, [&](std::ostream& os) {
    os.write(kMagic, 8);
    OutArchive ar{os};
    archive_state(ar, m, rng_text);
  });
}

void Simulation::load_checkpoint(const std::filesystem::path& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw Error(fmt::format("dem: cannot read checkpoint '{}'", path.string()));
  char magic[8];
  is.read(magic, 8);
  if (!is || std::memcmp(magic, kMagic, 8) != 0)
    throw Error(fmt::format("dem: '{}' is not a powderbench checkpoint (or from another version)", path.string()));
  Impl& m = *impl_;
  InArchive ar{is};
  std::string rng_text;
  archive_state(ar, m, rng_text);
  if (!is) throw Error(fmt::format("dem: checkpoint '{}' is truncated", path.string()));
  std::istringstream rng(rng_text);
  rng >> m.rng;
  const std::size_t n = m.e.size();
  bool ok = m.mesh_candidates.size() == n && m.mesh_memory.size() == n && m.plane_history.size() == n * m.planes.size() &&
            m.nl.offset.size() == n + 1 && m.mesh_ref_disp.size() == m.meshes.size() &&
            m.plane_cand_offset.size() == n + 1 && m.plane_ref_disp.size() == m.planes.size() &&
            m.factories.size() == m.sc.factories.size();
  for (const auto s : m.b.shape) ok = ok && s >= 0 && s < static_cast<int>(m.sc.shapes.size());
  if (!ok) throw Error(fmt::format("dem: checkpoint '{}' does not match this scenario", path.string()));
  m.pending_new_to_old.clear();
  m.list_wall_elements();
  m.part = {};
  m.derived_stale = true;
}


}  // namespace pb::dem
