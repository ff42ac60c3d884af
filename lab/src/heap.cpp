// heap: pour through the funnel into the thin box, then measure like the study (§4.1, §5.2).
#include "pb/lab/heap.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "lab_common.hpp"
#include "lab_plots.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/log.hpp"
#include "pb/core/mesh_file.hpp"
#include "pb/dem/scenario_reader.hpp"
#include "pb/lab/outlet_counter.hpp"
#include "segregation_setup.hpp"

namespace pb::lab {

namespace {

/// Where the funnel reaches down into the box, it should fit between the front and back walls:
/// a stem wider than the box crosses the walls' top edges and grains rest on them for ever
/// (an error); a cone that does holds fewer (a warning).
void check_funnel_fits_box(const ConfigNode& c, const FunnelSpec& f, const BoxSpec& box) {
  if (f.outlet_height >= box.height) return;
  if (f.outlet_diameter > box.depth)
    c.fail("outlet_diameter", fmt::format("{:.3g} mm is wider than the box depth {:.3g} mm, and the stem reaches into the "
                                          "box (outlet_height {:.3g} mm < box height {:.3g} mm): grains would rest on the "
                                          "front and back walls' top edges; narrow the outlet or raise outlet_height",
                                          f.outlet_diameter * 1e3, box.depth * 1e3, f.outlet_height * 1e3, box.height * 1e3));
  const double width = 2 * f.radius_at(std::min(box.height, f.top_z()));
  if (width > box.depth)
    log::warn("{}: {}: the funnel is {:.3g} mm wide at the box's top ({:.3g} mm), more than the box depth {:.3g} mm: "
              "grains may rest on the front and back walls' top edges inside it",
              c.file(), c.path("outlet_height"), width * 1e3, box.height * 1e3, box.depth * 1e3);
}

}  // namespace

HeapSetup read_heap_setup(const ConfigNode& c, const Scenario& s) {
  c.allow({"box", "funnel", "feed", "feed_height", "feed_region", "scale", "settle", "max_time", "column_width",
           "check_every", "outlet_bin", "segregation"});
  HeapSetup h;
  h.funnel_on = !c.is_false("funnel");
  const ConfigNode box = c.sub("box");
  const ConfigNode funnel = h.funnel_on ? c.sub("funnel") : ConfigNode(nlohmann::json::object(), c.file(), c.path("funnel"));
  h.box = read_box(box);
  h.box_material = dem::material_ref(box, "material", s);
  h.funnel = read_funnel(funnel, h.box);
  h.funnel_material = funnel.has("material") ? dem::material_ref(funnel, "material", s) : h.box_material;
  if (h.funnel_on) check_funnel_fits_box(funnel, h.funnel, h.box);
  h.feed = read_feed(c, "feed", s);
  h.feed_height = c.positive("feed_height", 0.0);
  if (c.has("feed_region")) {
    const ConfigNode fr = c.sub("feed_region");
    fr.allow({"min", "max"});
    h.feed_region = Eigen::AlignedBox3d(fr.vec3("min"), fr.vec3("max"));
    if (!(h.feed_region->max().array() > h.feed_region->min().array()).all()) fr.fail("max", "must exceed min on every axis");
  } else if (!h.funnel_on) {
    c.fail("feed_region", "is required with funnel: false");
  }
  h.scale = c.positive("scale", 1.0);
  if (c.has("segregation")) h.segregation = read_segregation(c.sub("segregation"), s);
  h.settle = read_settle(c);
  h.max_time = c.positive("max_time", h.max_time);
  h.check_every = c.positive("check_every", h.check_every);
  h.outlet_bin = c.positive("outlet_bin", h.outlet_bin);
  h.column_width = c.positive("column_width", 0.0);
  return h;
}

/// The scenario of the test: the config's, scaled, with the box, the funnel and the feed.
Scenario heap_scenario(Scenario sc, const HeapSetup& h) {
  scale_shapes(sc, h.scale);
  add_box_walls(sc, h.box, h.box_material);
  if (h.funnel_on) add_funnel_wall(sc, h.funnel, h.funnel_material);
  const double feed_height = h.feed_height > 0 ? h.feed_height : 0.3 * h.funnel.cone_height();
  add_feed(sc, h.feed, h.feed_region ? *h.feed_region : funnel_feed_region(h.funnel, feed_height), Eigen::Vector3d::Zero());
  const double d_max = largest_element_diameter(sc);
  if (h.funnel_on && h.funnel.outlet_diameter < 3 * d_max)
    log::warn("heap: the funnel outlet ({:.3g} mm) is under 3 particle diameters ({:.3g} mm): it may jam",
              h.funnel.outlet_diameter * 1e3, d_max * 1e3);
  const double half = 0.5 * std::max(h.box.width, h.funnel.top_diameter);
  sc.domain = Eigen::AlignedBox3d(Eigen::Vector3d(0.5 * h.box.width - half - 0.02, 0.5 * h.box.depth - half - 0.02, -0.01),
                                  Eigen::Vector3d(0.5 * h.box.width + half + 0.02, 0.5 * h.box.depth + half + 0.02,
                                                  h.funnel.top_z() + 0.05));
  sc.duration = h.max_time;
  sc.check();
  return sc;
}

namespace {

/// Outlet mass fraction per material in bins of `bin` seconds, for the materials in the heap.
OutletSeries outlet_series(const std::vector<Passage>& passages, double bin, const dem::MaterialTable& mats,
                           const std::map<std::string, double>& mass_by_material) {
  OutletSeries o;
  o.bin_seconds = bin;
  if (passages.empty()) return o;
  const double t0 = passages.front().t;
  const auto nb = static_cast<std::size_t>(std::floor((passages.back().t - t0) / bin)) + 1;
  std::vector<std::vector<double>> m(mats.size(), std::vector<double>(nb, 0.0));
  o.mass.assign(nb, 0.0);
  for (const auto& p : passages) {
    const auto k = static_cast<std::size_t>(std::floor((p.t - t0) / bin));
    m[p.material][k] += p.mass;
    o.mass[k] += p.mass;
  }
  for (std::size_t k = 0; k < nb; ++k) o.time.push_back(t0 + (k + 0.5) * bin);
  for (std::size_t i = 0; i < m.size(); ++i) {
    const std::string& name = mats.material(static_cast<int>(i)).name;
    if (!mass_by_material.count(name)) continue;
    auto& f = o.fraction[name];
    for (std::size_t k = 0; k < nb; ++k) f.push_back(o.mass[k] > 0 ? m[i][k] / o.mass[k] : 0.0);
  }
  return o;
}

/// The heap below the funnel outlet and inside the box: profile, angle, mass, density.
void measure_heap(const Simulation& sim, const HeapSetup& h, double column, HeapResult& r) {
  const auto& el = sim.elements();
  std::vector<Sphere> in_box;
  for (std::size_t k = 0; k < el.size(); ++k)
    if (el.x[k].z() < h.funnel.outlet_height && el.x[k].x() >= 0 && el.x[k].x() <= h.box.width)
      in_box.push_back({el.x[k], el.r[k]});
  r.profile = surface_profile(in_box, 0.0, h.box.width, column, 0.0);
  r.angle = angle_of_repose(r.profile);
  const auto& b = sim.bodies();
  const auto& mats = sim.scenario().materials;
  std::vector<double> by_material(mats.size(), 0.0);
  for (std::size_t i = 0; i < b.size(); ++i)
    if (b.x[i].z() < h.funnel.outlet_height) r.heap_mass += b.mass[i], by_material[b.material[i]] += b.mass[i];
  for (std::size_t i = 0; i < by_material.size(); ++i)
    if (by_material[i] > 0) r.mass_by_material[mats.material(static_cast<int>(i)).name] = by_material[i];
  r.heap_volume = r.angle.area * h.box.depth;
  r.bulk_density = r.heap_volume > 0 ? r.heap_mass / r.heap_volume : 0.0;
}

void write_heap_files(const std::filesystem::path& dir, const Simulation& sim, const HeapSetup& h, const HeapResult& r) {
  write_final_state(dir, sim);
  std::string prof = "x_m,height_m\n";
  for (std::size_t i = 0; i < r.profile.height.size(); ++i)
    prof += fmt::format("{:.6g},{}\n", r.profile.x_of(i),
                        std::isfinite(r.profile.height[i]) ? fmt::format("{:.6g}", r.profile.height[i]) : "");
  write_file_atomic(dir / "profile.csv", prof);
  if (h.funnel_on) write_stl_binary(dir / "funnel.stl", funnel_mesh(h.funnel), 1.0);
  write_stl_binary(dir / "box.stl", open_box_mesh(h.box), 1.0);
  plot_heap(dir, r);
}

/// The box interior from the floor to a diameter above the heap's top (the funnel's
/// particles above are left out), into out_dir/segregation.
nlohmann::json analyse_heap_segregation(const Simulation& sim, const HeapSetup& h, const HeapResult& r,
                                        const RunControl& rc) {
  const double d = largest_element_diameter(sim.scenario());
  double top = r.angle.height + d;
  if (!std::isfinite(top) || top <= d) top = highest_element_top(sim);
  const Eigen::AlignedBox3d region(Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d(h.box.width, h.box.depth, std::min(top, h.box.height)));
  std::optional<std::filesystem::path> dir;
  if (rc.out_dir) dir = *rc.out_dir / "segregation";
  return analyse_state(sim, *h.segregation, region, dir);
}

}  // namespace

HeapResult run_heap(const Scenario& scenario, const HeapSetup& h, const RunControl& rc) {
  const ThreadScope threads(rc.threads);
  Simulation sim(heap_scenario(scenario, h));
  const double column = h.column_width > 0 ? h.column_width : 2 * largest_element_diameter(sim.scenario());
  SettleTracker settle{h.settle};
  OutletCounter outlet(h.funnel.outlet_height);
  double t_empty = -1;
  bool finished = false;  // settled: a resumed finished run only measures again
  // Checkpoint: the engine's state plus what the measurement has gathered so far.
  const Checkpointing ck = lab_checkpoints(sim, rc, "heap", [&] {
    nlohmann::json st = outlet.to_json();
    st["t_empty"] = t_empty;
    st["settle_since"] = settle.since;
    st["finished"] = finished;
    return st;
  });
  if (rc.resume) {
    const auto st = resume_lab_run(sim, rc, "heap");
    t_empty = st.at("t_empty").get<double>();
    settle.since = st.at("settle_since").get<double>();
    finished = st.value("finished", false);
    outlet.from_json(st);
  }
  HeapResult r;
  r.settled = finished || run_checked(sim, h.check_every, h.max_time, rc, "heap", [&] {
    const long in_funnel = outlet.update(sim);
    const bool fed = sim.factories_done();
    if (fed && in_funnel == 0 && t_empty < 0) t_empty = sim.time();
    return settle.update(sim.time(), rms_speed(sim), fed && in_funnel == 0);
  }, ck, "series", &settle);
  finished = r.settled;
  ck.save_now();
  if (!r.settled) log::warn("heap: stopped at max_time {} s before the heap settled", h.max_time);

  r.seed = sim.scenario().seed;
  r.scale = h.scale;
  r.column_width = column;
  r.box = h.box;
  r.funnel = h.funnel;
  measure_heap(sim, h, column, r);
  r.outlet = outlet_series(outlet.passages(), h.outlet_bin, sim.scenario().materials, r.mass_by_material);
  if (!outlet.passages().empty()) r.first_out = outlet.passages().front().t;
  if (t_empty >= 0) r.funnel_empty = t_empty;
  if (r.first_out && r.funnel_empty) r.discharge_time = *r.funnel_empty - *r.first_out;
  r.run = run_summary(sim);
  if (h.segregation) r.segregation = analyse_heap_segregation(sim, h, r, rc);
  if (rc.out_dir) write_heap_files(*rc.out_dir, sim, h, r);
  log::info("heap: angle of repose {:.2f}° (fit {:.2f}°), height {:.1f} mm, mass {:.2f} g, bulk density {:.0f} kg/m³",
            r.angle.angle_deg, r.angle.fit_angle_deg, r.angle.height * 1e3, r.heap_mass * 1e3, r.bulk_density);
  return r;
}

nlohmann::json to_json(const HeapResult& r) {
  nlohmann::json outlet = {{"bin_seconds", r.outlet.bin_seconds}};
  if (!r.outlet.time.empty()) {
    outlet["time"] = r.outlet.time;
    outlet["mass"] = r.outlet.mass;
    outlet["mass_fraction"] = r.outlet.fraction;
  }
  nlohmann::json j = {{"test", "heap"},
          {"seed", r.seed},
          {"scale", r.scale},
          {"settled", r.settled},
          {"angle_of_repose_deg", r.angle.angle_deg},
          {"angle_of_repose_fit_deg", r.angle.fit_angle_deg},
          {"left", slope_json(r.angle.left)},
          {"right", slope_json(r.angle.right)},
          {"heap_height", r.angle.height},
          {"heap_peak_x", r.angle.peak_x},
          {"heap_mass", r.heap_mass},
          {"heap_mass_by_material", r.mass_by_material},
          {"heap_volume", r.heap_volume},
          {"bulk_density", r.bulk_density},
          {"column_width", r.column_width},
          {"discharge",
           {{"first_out", optional_json(r.first_out)},
            {"funnel_empty", optional_json(r.funnel_empty)},
            {"discharge_time", optional_json(r.discharge_time)}}},
          {"outlet", outlet},
          {"box", {{"width", r.box.width}, {"depth", r.box.depth}, {"height", r.box.height}}},
          {"funnel", funnel_json(r.funnel)},
          {"run", to_json(r.run)},
          {"units", {{"angles", "deg"}, {"lengths", "m"}, {"mass", "kg"}, {"density", "kg/m^3"}, {"time", "s"}}}};
  if (!r.segregation.is_null()) j["segregation"] = r.segregation;
  return j;
}

}  // namespace pb::lab
