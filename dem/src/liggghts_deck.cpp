// The scenario as LIGGGHTS 3.8 input: one line per concept, in the order LIGGGHTS needs them.
#include "pb/dem/liggghts_deck.hpp"

#include <fmt/format.h>

#include <cmath>
#include <algorithm>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/core/json_file.hpp"
#include "pb/core/mesh_file.hpp"
#include "pb/core/primes.hpp"
#include "pb/dem/wall_geometry.hpp"

namespace pb::dem {
namespace {

/// Distinct prime seeds, one per fix that takes one, following the scenario's seed.
struct Seeds {
  long last;
  explicit Seeds(unsigned long seed) : last(15485862 + 104729 * static_cast<long>(seed % 10000)) {}
  long next() { return last = next_prime(last + 1000); }
};

/// What LIGGGHTS-PUBLIC cannot take, named, before anything is written.
void refuse_unsupported(const Scenario& s) {
  const auto& m = s.materials;
  for (std::size_t a = 0; a < m.size(); ++a)
    for (std::size_t b = a; b < m.size(); ++b)
      if (m.has_pair(a, b) && m.interaction(a, b).surface_energy > 0)
        throw Error(fmt::format("export liggghts: interactions[{},{}] has surface_energy > 0 (JKR); LIGGGHTS-PUBLIC has no JKR "
                                "(its `cohesion sjkr` is another law): set it to 0 to export",
                                m.material(a).name, m.material(b).name));
  if (!s.particles.empty())
    throw Error("export liggghts: the scenario has initial particles; only factories are exported (start from a "
                "factory, or run the settling in powderbench)");
  for (std::size_t f = 0; f < s.factories.size(); ++f)
    if (!s.factories[f].size.is_fixed())
      throw Error(fmt::format("export liggghts: factories[{}].size is a distribution; only a fixed size is exported", f));
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    if (s.walls[w].motion.kind != Motion::Kind::none && s.walls[w].motion.start > 0)
      throw Error(fmt::format("export liggghts: walls[{}].motion.start > 0; LIGGGHTS' move/mesh starts with the run", w));
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    if (s.walls[w].motion.spin.active())
      throw Error(fmt::format("export liggghts: walls[{}].motion.rotate is not exported (write the deck's move/mesh "
                              "rotate by hand)", w));
}

/// Materials a factory inserts (the others are wall materials).
std::vector<bool> particle_materials(const Scenario& s) {
  std::vector<bool> used(s.materials.size(), false);
  for (const auto& f : s.factories) used[f.material] = true;
  return used;
}

std::string per_type(const Scenario& s, double (*value)(const Material&)) {
  std::string out;
  for (std::size_t i = 0; i < s.materials.size(); ++i) out += fmt::format(" {:.9g}", value(s.materials.material(i)));
  return out;
}

/// A pair table row-major over the atom types; unset pairs take the defaults (Interaction{}).
std::string per_pair(const Scenario& s, const std::function<double(int, int)>& value) {
  std::string out = fmt::format(" {}", s.materials.size());
  for (std::size_t a = 0; a < s.materials.size(); ++a)
    for (std::size_t b = 0; b < s.materials.size(); ++b) out += fmt::format(" {:.9g}", value(a, b));
  return out;
}

const Interaction& pair(const Scenario& s, int a, int b) {
  static const Interaction defaults;
  return s.materials.has_pair(a, b) ? s.materials.interaction(a, b) : defaults;
}

}  // namespace

DeckReport write_liggghts_deck(const Scenario& s, const std::filesystem::path& dir, const DeckOptions& o) {
  refuse_unsupported(s);
  DeckReport rep;
  rep.dt = resolve_time_step(s);
  const double duration = o.duration > 0 ? o.duration : s.duration;
  rep.steps = static_cast<long>(std::ceil(duration / rep.dt - 1e-9));
  const Eigen::AlignedBox3d domain = scene_extent(s);
  const auto is_particle = particle_materials(s);
  bool rolling = false;
  for (std::size_t a = 0; a < s.materials.size(); ++a)
    for (std::size_t b = 0; b < s.materials.size(); ++b) rolling = rolling || pair(s, a, b).rolling_friction > 0;
  if (rolling)
    rep.warnings.push_back(
        "rolling friction mapped to LIGGGHTS' `rolling_friction cdt` (torque on the relative rotation; ours: EDEM's, on "
        "each particle's own), with mu_r doubled between particles (R* = R/2) and kept against walls: angles differ");
  bool clumps = false;
  for (const auto& f : s.factories) clumps = clumps || s.shapes[f.shape].spheres.size() > 1;
  double d_max = 0;
  for (const auto& f : s.factories) d_max = std::max(d_max, 2 * s.shapes[f.shape].max_radius() * f.size.mean);

  std::filesystem::create_directories(dir / "walls");
  std::filesystem::create_directories(dir / "templates");
  std::ostringstream in;
  in << fmt::format("# LIGGGHTS 3.8 deck written by `powderbench export liggghts` from {}\n", o.source.empty() ? "a scenario" : o.source);
  in << fmt::format("# Run: cd {} && mpirun -np N liggghts -in in.liggghts ; read back: powderbench import liggghts "
                    "final.dump --deck {} -o spheres.csv\n",
                    dir.filename().string(), dir.filename().string());
  for (const auto& w : rep.warnings) in << "# WARNING: " << w << "\n";
  if (s.substep_normal)
    in << "# LIGGGHTS evaluates each contact once per step: compare with powderbench's normal_integration: verlet "
          "(its default sub-steps impacts)\n";
  in << "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n";
  in << fmt::format("region domain block {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} units box\n", domain.min().x(),
                    domain.max().x(), domain.min().y(), domain.max().y(), domain.min().z(), domain.max().z());
  in << fmt::format("create_box {} domain\n", s.materials.size());
  in << fmt::format("neighbor {:.6g} bin\nneigh_modify delay 0\n", 0.2 * d_max);
  in << "# atom types: 1 = " << s.materials.material(0).name;
  for (std::size_t i = 1; i < s.materials.size(); ++i) in << fmt::format(", {} = {}", i + 1, s.materials.material(i).name);
  in << "\n";
  in << "fix m1 all property/global youngsModulus peratomtype" << per_type(s, [](const Material& m) { return m.youngs_modulus(); }) << "\n";
  in << "fix m2 all property/global poissonsRatio peratomtype" << per_type(s, [](const Material& m) { return m.poisson; }) << "\n";
  in << "fix m3 all property/global coefficientRestitution peratomtypepair"
     << per_pair(s, [&](int a, int b) { return pair(s, a, b).restitution; }) << "\n";
  in << "fix m4 all property/global coefficientFriction peratomtypepair"
     << per_pair(s, [&](int a, int b) { return pair(s, a, b).friction; }) << "\n";
  const std::string model = std::string("model hertz tangential history") + (rolling ? " rolling_friction cdt" : "");
  if (rolling)
    in << "fix m5 all property/global coefficientRollingFriction peratomtypepair"
       << per_pair(s, [&](int a, int b) {
            return pair(s, a, b).rolling_friction * (is_particle[a] && is_particle[b] ? 2.0 : 1.0);
          })
       << "\n";
  in << "pair_style gran " << model << "\npair_coeff * *\n";
  in << fmt::format("timestep {:.9g}\n", rep.dt);
  const double g = s.gravity.norm();
  if (g > 0) in << fmt::format("fix gravi all gravity {:.9g} vector {:.9g} {:.9g} {:.9g}\n", g, s.gravity.x() / g, s.gravity.y() / g, s.gravity.z() / g);

  // Walls: every kind as triangles (planes and cylinders cut to the domain, just inside it).
  const Eigen::Vector3d inset = domain.sizes() * 1e-4;
  const Eigen::AlignedBox3d cut(domain.min() + inset, domain.max() - inset);
  std::string meshes;
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const TriMesh m = wall_surface(s.walls[w], cut);
    if (m.faces.empty()) {
      rep.warnings.push_back(fmt::format("walls[{}] lies outside the domain and is left out", w));
      continue;
    }
    const std::string file = fmt::format("walls/wall_{}.stl", w);
    write_stl_binary(dir / file, m, 1.0);
    in << fmt::format("fix w{} all mesh/surface file {} type {}{}\n", w, file, s.walls[w].material + 1,
                      s.walls[w].name.empty() ? "" : "  # " + s.walls[w].name);
    meshes += fmt::format(" w{}", w);
  }
  if (!meshes.empty()) {
    in << fmt::format("fix walls all wall/gran {} mesh n_meshes {} meshes{}\n", model,
                      std::count(meshes.begin(), meshes.end(), 'w'), meshes);
    for (std::size_t w = 0; w < s.walls.size(); ++w) {
      const Motion& mo = s.walls[w].motion;
      if (mo.kind == Motion::Kind::translate)
        in << fmt::format("fix move{} all move/mesh mesh w{} linear {:.9g} {:.9g} {:.9g}\n", w, w, mo.velocity.x(),
                          mo.velocity.y(), mo.velocity.z());
      if (mo.kind == Motion::Kind::vibrate) {
        const Eigen::Vector3d a = mo.amplitude * mo.axis.normalized();
        in << fmt::format("fix move{} all move/mesh mesh w{} wiggle amplitude {:.9g} {:.9g} {:.9g} period {:.9g}\n", w, w,
                          a.x(), a.y(), a.z(), 1.0 / mo.frequency);
      }
    }
  }

  // One template per factory, its distribution, its insertion.
  Seeds seeds(s.seed);
  int multisphere_type = 0;
  for (std::size_t f = 0; f < s.factories.size(); ++f) {
    const Factory& fa = s.factories[f];
    const Shape& sh = s.shapes[fa.shape];
    const Material& mat = s.materials.material(fa.material);
    const double k = fa.size.mean;
    if (!clumps) {
      in << fmt::format("fix pt{} all particletemplate/sphere {} atom_type {} density constant {:.9g} radius constant {:.9g}\n",
                        f, seeds.next(), fa.material + 1, mat.density, sh.spheres[0].radius * k);
    } else {
      // Spheres too become one-sphere multisphere templates: fix multisphere integrates every body.
      const std::string file = fmt::format("templates/{}_{}.txt", sh.name, f);
      std::string rows;
      for (const auto& e : sh.spheres) rows += fmt::format("{:.9g} {:.9g} {:.9g} {:.9g}\n", e.centre.x(), e.centre.y(), e.centre.z(), e.radius);
      write_file_atomic(dir / file, rows);
      const double mass = mat.density * sh.volume * k * k * k, k5 = std::pow(k, 5);
      in << fmt::format("fix pt{} all particletemplate/multisphere {} atom_type {} density constant {:.9g} nspheres {} ntry "
                        "1000000 spheres file {} scale {:.9g} type {} mass {:.9g} inertia_tensor {:.9g} 0 0 {:.9g} 0 {:.9g} "
                        "use_density\n",
                        f, seeds.next(), fa.material + 1, mat.density, sh.spheres.size(), file, k, ++multisphere_type, mass,
                        mat.density * sh.inertia.x() * k5, mat.density * sh.inertia.y() * k5, mat.density * sh.inertia.z() * k5);
    }
    in << fmt::format("fix pdd{} all particledistribution/discrete {} 1 pt{} 1.0\n", f, seeds.next(), f);
    in << fmt::format("region ins{} block {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} units box\n", f, fa.region_min.x(),
                      fa.region_max.x(), fa.region_min.y(), fa.region_max.y(), fa.region_min.z(), fa.region_max.z());
    const long start = static_cast<long>(std::llround(fa.start / rep.dt));
    const std::string common = fmt::format("seed {} distributiontemplate pdd{}", seeds.next(), f);
    const std::string vel = fmt::format("vel constant {:.9g} {:.9g} {:.9g}", fa.velocity.x(), fa.velocity.y(), fa.velocity.z());
    if (fa.count_mode()) {
      in << fmt::format("fix ins{} all insert/pack {} insert_every once overlapcheck yes all_in yes {} particles_in_region {} "
                        "region ins{} ntry_mc 10000{}\n",
                        f, common, vel, fa.count, f, start > 0 ? fmt::format(" start {}", start) : "");
    } else {
      // Batches every 2 ms of process (at least one step), as powderbench's factory fills continuously.
      const long every = std::max(1L, static_cast<long>(std::llround(2e-3 / rep.dt)));
      in << fmt::format("fix ins{} all insert/rate/region {} mass {:.9g} massrate {:.9g} insert_every {} overlapcheck yes "
                        "all_in yes {} region ins{} ntry_mc 10000{}\n",
                        f, common, fa.total_mass, fa.mass_rate, every, vel, f, start > 0 ? fmt::format(" start {}", start) : "");
    }
  }
  in << (clumps ? "fix ms all multisphere\n" : "fix integr all nve/sphere\n");
  in << fmt::format("thermo {}\nthermo_style custom step atoms ke cpu\n", std::max(1L, rep.steps / 100));
  if (s.output.every > 0)
    in << fmt::format("dump snapshots all custom {} spheres_*.dump id type x y z radius\n",
                      std::max(1L, static_cast<long>(std::llround(s.output.every / rep.dt))));
  in << fmt::format("run {}\n", rep.steps);
  in << "dump final all custom 1 final.dump id type x y z radius\nrun 0\n";
  write_file_atomic(dir / "in.liggghts", in.str());
  nlohmann::json types = nlohmann::json::array();
  for (std::size_t i = 0; i < s.materials.size(); ++i) types.push_back(s.materials.material(i).name);
  write_file_atomic(dir / "types.json", nlohmann::json{{"types", types},
                                                       {"dt", rep.dt},
                                                       {"steps", rep.steps},
                                                       {"warnings", rep.warnings},
                                                       {"units", {{"dt", "s"}}}}
                                                .dump(2) + "\n");
  return rep;
}

std::vector<std::string> read_deck_types(const std::filesystem::path& deck_dir) {
  const nlohmann::json j = read_json_file(deck_dir / "types.json");
  if (!j.contains("types") || !j["types"].is_array())
    throw Error(fmt::format("{}: no `types` list (not a powderbench LIGGGHTS deck?)", (deck_dir / "types.json").string()));
  std::vector<std::string> out;
  for (const auto& t : j["types"]) {
    if (!t.is_string()) throw Error(fmt::format("{}: `types` must be material names", (deck_dir / "types.json").string()));
    out.push_back(t.get<std::string>());
  }
  return out;
}

std::vector<DumpSphere> read_liggghts_dump(const std::filesystem::path& path, const std::vector<std::string>& type_names) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot open file", path.string()));
  const auto bytes = std::filesystem::file_size(path);
  std::vector<DumpSphere> out;
  std::string line;
  long line_no = 0, atoms = -1;
  auto fail = [&](const std::string& why) { throw Error(fmt::format("{}:{}: {}", path.string(), line_no, why)); };
  while (std::getline(in, line)) {
    ++line_no;
    if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      ++line_no;
      if (!std::getline(in, line) || std::sscanf(line.c_str(), "%ld", &atoms) != 1 || atoms < 0) fail("bad atom count");
      if (static_cast<double>(atoms) * 10 > static_cast<double>(bytes)) fail(fmt::format("{} atoms cannot fit in the file", atoms));
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      if (line.rfind("ITEM: ATOMS id type x y z radius", 0) != 0) fail("expected the columns `id type x y z radius`");
      if (atoms < 0) fail("ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
      out.clear();  // a later snapshot replaces an earlier one
      out.reserve(static_cast<std::size_t>(atoms));
      for (long k = 0; k < atoms; ++k) {
        ++line_no;
        if (!std::getline(in, line)) fail("the file ends inside the atom list");
        DumpSphere d;
        int type = 0;
        double x = 0, y = 0, z = 0, r = 0;
        if (std::sscanf(line.c_str(), "%ld %d %lf %lf %lf %lf", &d.id, &type, &x, &y, &z, &r) != 6) fail("bad atom line");
        if (type < 1 || type > static_cast<int>(type_names.size())) fail(fmt::format("atom type {} is not in the deck's types", type));
        if (!(r > 0) || !std::isfinite(x + y + z + r)) fail("bad position or radius");
        d.material = type_names[type - 1];
        d.sphere = {{x, y, z}, r};
        out.push_back(d);
      }
    }
  }
  if (out.empty()) throw Error(fmt::format("{}: no atoms (not a LIGGGHTS custom dump?)", path.string()));
  return out;
}

}  // namespace pb::dem
