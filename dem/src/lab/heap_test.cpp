// powderbench heap — pour through the funnel into the thin box; angle of repose (study
// method and line fit), heap height, mass, bulk density, funnel discharge time, outlet mass
// fraction of each material vs time.
#include <fmt/format.h>

#include <cmath>
#include <unordered_set>

#include "lab_common.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/core/mesh_file.hpp"
#include "pb/dem/lab/heap_profile.hpp"
#include "pb/dem/lab/lab_geometry.hpp"

namespace pb::dem::lab {

BoxSpec read_box(const Cfg& c) {
  c.allow({"width", "depth", "height", "material"});
  BoxSpec b;
  b.width = c.positive("width", b.width);
  b.depth = c.positive("depth", b.depth);
  b.height = c.positive("height", b.height);
  return b;
}

FunnelSpec read_funnel(const Cfg& c, const BoxSpec& box) {
  c.allow({"top_diameter", "outlet_diameter", "half_angle", "stem_length", "outlet_height", "material", "segments"});
  FunnelSpec f;
  f.top_diameter = c.positive("top_diameter", f.top_diameter);
  f.outlet_diameter = c.positive("outlet_diameter", f.outlet_diameter);
  f.half_angle_deg = c.positive("half_angle", f.half_angle_deg);
  f.stem_length = c.number("stem_length", f.stem_length);
  f.outlet_height = c.positive("outlet_height", box.height);
  f.segments = static_cast<int>(c.integer("segments", f.segments));
  f.axis = {0.5 * box.width, 0.5 * box.depth};
  if (f.outlet_diameter >= f.top_diameter) c.fail("outlet_diameter", "must be smaller than top_diameter");
  if (f.half_angle_deg >= 89) c.fail("half_angle", "must be below 89 degrees");
  if (f.stem_length < 0) c.fail("stem_length", "must be >= 0");
  if (f.segments < 8) c.fail("segments", "must be >= 8");
  return f;
}

/// Box walls: floor and side planes (infinite), front and back as finite rectangles so the
/// wider funnel above the box is not cut by them.
void add_box_walls(Scenario& s, const BoxSpec& b, int material) {
  auto plane = [&](const char* name, Eigen::Vector3d p, Eigen::Vector3d n) {
    Wall w;
    w.kind = Wall::Kind::plane;
    w.name = name;
    w.point = p;
    w.normal = n;
    w.material = material;
    s.walls.push_back(w);
  };
  plane("floor", {0, 0, 0}, {0, 0, 1});
  plane("left", {0, 0, 0}, {1, 0, 0});
  plane("right", {b.width, 0, 0}, {-1, 0, 0});
  auto rect = [&](const char* name, double y) {
    Wall w;
    w.kind = Wall::Kind::mesh;
    w.name = name;
    w.material = material;
    w.mesh = rectangle_mesh({0, y, 0}, {b.width, 0, 0}, {0, 0, b.height});
    s.walls.push_back(w);
  };
  rect("front", 0.0);
  rect("back", b.depth);
}

void add_funnel_wall(Scenario& s, const FunnelSpec& f, int material) {
  Wall w;
  w.kind = Wall::Kind::mesh;
  w.name = "funnel";
  w.material = material;
  w.mesh = funnel_mesh(f);
  s.walls.push_back(w);
}

/// Factory region inside the funnel's upper cone.
Eigen::AlignedBox3d funnel_feed_region(const FunnelSpec& f, double feed_height) {
  const double z1 = f.top_z() - 0.05 * f.cone_height(), z0 = z1 - feed_height;
  const double a = 0.7 * f.radius_at(z0) / std::sqrt(2.0);
  return {Eigen::Vector3d(f.axis.x() - a, f.axis.y() - a, z0), Eigen::Vector3d(f.axis.x() + a, f.axis.y() + a, z1)};
}

nlohmann::json run_heap(const std::filesystem::path& config, const LabOptions& o) {
  auto [sc, c] = load_lab_config(config, "heap", o);
  c.allow({"box", "funnel", "feed", "feed_height", "feed_region", "scale", "settle", "max_time", "column_width",
           "check_every", "outlet_bin"});
  const bool with_funnel = !c.is_false("funnel");  // `funnel: false`: feed straight from `feed_region`
  const Cfg box_cfg = c.sub("box"), funnel_cfg = with_funnel ? c.sub("funnel") : Cfg(nlohmann::json::object(), c.file(), "heap.funnel");
  const BoxSpec box = read_box(box_cfg);
  const FunnelSpec funnel = read_funnel(funnel_cfg, box);
  const double scale = c.positive("scale", 1.0);
  scale_shapes(sc, scale);
  const int box_mat = material_index(sc, box_cfg.text("material"), box_cfg, "material");
  const int funnel_mat = material_index(sc, funnel_cfg.text("material", box_cfg.text("material")), funnel_cfg, "material");
  add_box_walls(sc, box, box_mat);
  if (with_funnel) add_funnel_wall(sc, funnel, funnel_mat);
  Eigen::AlignedBox3d feed_region = funnel_feed_region(funnel, c.positive("feed_height", 0.3 * funnel.cone_height()));
  if (c.has("feed_region")) {
    const Cfg fr = c.sub("feed_region");
    fr.allow({"min", "max"});
    feed_region = Eigen::AlignedBox3d(fr.vec3("min", Eigen::Vector3d::Zero()), fr.vec3("max", Eigen::Vector3d::Zero()));
    if (!(feed_region.max().array() > feed_region.min().array()).all()) fr.fail("max", "must exceed min on every axis");
  } else if (!with_funnel) {
    c.fail("feed_region", "is required with funnel: false");
  }
  add_feed(sc, c, "feed", feed_region, Eigen::Vector3d::Zero());
  const double d_max = largest_element_diameter(sc);
  if (with_funnel && funnel.outlet_diameter < 3 * d_max)
    log::warn("heap: the funnel outlet ({:.3g} mm) is under 3 particle diameters ({:.3g} mm): it may jam",
              funnel.outlet_diameter * 1e3, d_max * 1e3);
  const double half = 0.5 * std::max(box.width, funnel.top_diameter);
  sc.domain = Eigen::AlignedBox3d(Eigen::Vector3d(0.5 * box.width - half - 0.02, 0.5 * box.depth - half - 0.02, -0.01),
                                  Eigen::Vector3d(0.5 * box.width + half + 0.02, 0.5 * box.depth + half + 0.02,
                                                  funnel.top_z() + 0.05));
  const double max_time = c.positive("max_time", 10.0);
  const double check_dt = c.positive("check_every", 1e-3);
  const double outlet_bin = c.positive("outlet_bin", 0.1);
  const double column = c.positive("column_width", 2 * d_max);
  SettleTracker settle = settle_tracker(c);
  sc.duration = max_time;
  sc.check();

  Simulation sim(std::move(sc));
  std::unordered_set<long> out_ids;
  struct Passage { double t; int material; double mass; };
  std::vector<Passage> passages;
  double t_empty = -1;
  // Checkpoint: the engine's state plus what the measurement has gathered so far.
  const Checkpointing ck = lab_checkpoints(sim, o, "heap", [&] {
    nlohmann::json st = {{"t_empty", t_empty}, {"settle_since", settle.since}};
    st["out_ids"] = std::vector<long>(out_ids.begin(), out_ids.end());
    for (const auto& p : passages) st["passages"].push_back({p.t, p.material, p.mass});
    return st;
  });
  if (o.resume) {
    const auto st = resume_lab_run(sim, o, "heap");
    t_empty = st.at("t_empty").get<double>();
    settle.since = st.at("settle_since").get<double>();
    for (long id : st.at("out_ids")) out_ids.insert(id);
    if (st.contains("passages"))
      for (const auto& p : st["passages"]) passages.push_back({p[0].get<double>(), p[1].get<int>(), p[2].get<double>()});
  }
  const bool settled = run_checked(sim, check_dt, max_time, o.progress, "heap", [&] {
    const auto& b = sim.bodies();
    long in_funnel = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (b.x[i].z() >= funnel.outlet_height) {
        ++in_funnel;
      } else if (out_ids.insert(b.id[i]).second) {
        passages.push_back({sim.time(), b.material[i], b.mass[i]});
      }
    }
    const bool fed = sim.factories_done();
    if (fed && in_funnel == 0 && t_empty < 0) t_empty = sim.time();
    return settle.update(sim.time(), rms_speed(sim), fed && in_funnel == 0);
  }, ck);
  ck.save();
  if (!settled) log::warn("heap: stopped at max_time {} s before the heap settled", max_time);

  // Heap measurements from the particles inside the box.
  const auto& el = sim.elements();
  std::vector<Sphere> in_box;
  for (std::size_t k = 0; k < el.size(); ++k)
    if (el.x[k].z() < funnel.outlet_height && el.x[k].x() >= 0 && el.x[k].x() <= box.width) in_box.push_back({el.x[k], el.r[k]});
  const HeapProfile profile = surface_profile(in_box, 0.0, box.width, column, 0.0);
  const ReposeAngle aor = angle_of_repose(profile);
  double heap_mass = 0;
  const auto& b = sim.bodies();
  const auto& sc2 = sim.scenario();
  std::vector<double> mass_by_material(sc2.materials.size(), 0.0);
  for (std::size_t i = 0; i < b.size(); ++i)
    if (b.x[i].z() < funnel.outlet_height) heap_mass += b.mass[i], mass_by_material[b.material[i]] += b.mass[i];
  const double heap_volume = aor.area * box.depth;

  // Outlet mass fraction per material in bins of outlet_bin seconds.
  nlohmann::json outlet = {{"bin_seconds", outlet_bin}};
  if (!passages.empty()) {
    const double t0 = passages.front().t;
    const auto nb = static_cast<std::size_t>(std::floor((passages.back().t - t0) / outlet_bin)) + 1;
    std::vector<std::vector<double>> m(sc2.materials.size(), std::vector<double>(nb, 0.0));
    std::vector<double> total(nb, 0.0);
    for (const auto& p : passages) {
      const auto k = static_cast<std::size_t>(std::floor((p.t - t0) / outlet_bin));
      m[p.material][k] += p.mass;
      total[k] += p.mass;
    }
    std::vector<double> times;
    for (std::size_t k = 0; k < nb; ++k) times.push_back(t0 + (k + 0.5) * outlet_bin);
    outlet["time"] = times;
    outlet["mass"] = total;
    nlohmann::json frac = nlohmann::json::object();
    for (std::size_t i = 0; i < m.size(); ++i) {
      if (mass_by_material[i] == 0) continue;
      std::vector<double> f;
      for (std::size_t k = 0; k < nb; ++k) f.push_back(total[k] > 0 ? m[i][k] / total[k] : 0.0);
      frac[sc2.materials.material(static_cast<int>(i)).name] = f;
    }
    outlet["mass_fraction"] = frac;
  }
  nlohmann::json mats = nlohmann::json::object();
  for (std::size_t i = 0; i < mass_by_material.size(); ++i)
    if (mass_by_material[i] > 0) mats[sc2.materials.material(static_cast<int>(i)).name] = mass_by_material[i];

  nlohmann::json r = {
      {"test", "heap"},
      {"config", config.string()},
      {"seed", sc2.seed},
      {"scale", scale},
      {"settled", settled},
      {"angle_of_repose_deg", aor.angle_deg},
      {"angle_of_repose_fit_deg", aor.fit_angle_deg},
      {"left", slope_json(aor.left)},
      {"right", slope_json(aor.right)},
      {"heap_height", aor.height},
      {"heap_peak_x", aor.peak_x},
      {"heap_mass", heap_mass},
      {"heap_mass_by_material", mats},
      {"heap_volume", heap_volume},
      {"bulk_density", heap_volume > 0 ? heap_mass / heap_volume : 0.0},
      {"column_width", column},
      {"discharge",
       {{"first_out", passages.empty() ? nlohmann::json(nullptr) : nlohmann::json(passages.front().t)},
        {"funnel_empty", t_empty >= 0 ? nlohmann::json(t_empty) : nlohmann::json(nullptr)},
        {"discharge_time", t_empty >= 0 && !passages.empty() ? nlohmann::json(t_empty - passages.front().t) : nlohmann::json(nullptr)}}},
      {"outlet", outlet},
      {"box", {{"width", box.width}, {"depth", box.depth}, {"height", box.height}}},
      {"funnel", {{"top_diameter", funnel.top_diameter}, {"outlet_diameter", funnel.outlet_diameter},
                  {"half_angle_deg", funnel.half_angle_deg}, {"stem_length", funnel.stem_length},
                  {"outlet_height", funnel.outlet_height}}},
      {"run", run_json(sim)}};
  write_final_state(o.out_dir, sim);
  std::string prof = "x,height\n";
  for (std::size_t i = 0; i < profile.height.size(); ++i)
    prof += fmt::format("{:.6g},{}\n", profile.x_of(i), std::isfinite(profile.height[i]) ? fmt::format("{:.6g}", profile.height[i]) : "");
  write_file_atomic(o.out_dir / "profile.csv", prof);
  if (with_funnel) write_stl_binary(o.out_dir / "funnel.stl", funnel_mesh(funnel), 1.0);
  write_stl_binary(o.out_dir / "box.stl", open_box_mesh(box), 1.0);
  write_report(o.out_dir, "heap", r);
  log::info("heap: angle of repose {:.2f}° (fit {:.2f}°), height {:.1f} mm, mass {:.2f} g, bulk density {:.0f} kg/m³",
            aor.angle_deg, aor.fit_angle_deg, aor.height * 1e3, heap_mass * 1e3, heap_volume > 0 ? heap_mass / heap_volume : 0.0);
  return r;
}

}  // namespace pb::dem::lab
