// drum: fill a horizontal cylinder while still, then turn it; the dynamic angle of repose of
// the free surface and the radial and axial segregation of each material, sampled per turn.
#include "pb/lab/drum.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "lab_common.hpp"
#include "lab_plots.hpp"
#include "pb/core/json_file.hpp"
#include "pb/core/log.hpp"
#include "pb/core/plot.hpp"
#include "pb/core/statistics.hpp"
#include "pb/dem/scenario_reader.hpp"
#include "pb/lab/line_fit.hpp"

namespace pb::lab {

DrumSetup read_drum_setup(const ConfigNode& c, const Scenario& s) {
  c.allow({"drum", "feed", "fill", "fill_solid_fraction", "rpm", "revolutions", "warmup_revolutions",
           "samples_per_revolution", "settle", "fill_time_limit", "scale", "check_every", "axial_bins", "surface"});
  DrumSetup d;
  const ConfigNode dr = c.sub("drum");
  dr.allow({"diameter", "length", "material", "end_material", "end_walls"});
  d.diameter = dr.positive("diameter", d.diameter);
  d.length = dr.positive("length", d.length);
  d.material = dem::material_ref(dr, "material", s);
  d.end_material = dr.has("end_material") ? dem::material_ref(dr, "end_material", s) : d.material;
  const std::string ends = dr.text("end_walls", "turn");
  if (ends != "turn" && ends != "still") dr.fail("end_walls", fmt::format("'{}': use turn (with the drum) or still", ends));
  d.end_walls_turn = ends == "turn";
  d.feed = read_feed(c, "feed", s);
  d.fill = c.positive("fill", 0.0);
  if (d.fill >= 1) c.fail("fill", "is a fraction of the drum's volume, below 1");
  d.fill_solid_fraction = c.positive("fill_solid_fraction", d.fill_solid_fraction);
  if (d.fill_solid_fraction >= 0.75) c.fail("fill_solid_fraction", "must be below 0.75 (a granular bed)");
  d.rpm = c.number("rpm", d.rpm);
  if (!(std::abs(d.rpm) > 0)) c.fail("rpm", "must be non-zero (sign: sense about +y)");
  d.revolutions = c.positive("revolutions", d.revolutions);
  d.warmup_revolutions = c.number("warmup_revolutions", d.warmup_revolutions);
  if (!(d.warmup_revolutions >= 0 && d.warmup_revolutions < d.revolutions))
    c.fail("warmup_revolutions", "must be in [0, revolutions)");
  d.samples_per_revolution = static_cast<int>(c.integer("samples_per_revolution", d.samples_per_revolution));
  if (d.samples_per_revolution < 1 || d.samples_per_revolution > 3600) c.fail("samples_per_revolution", "must be in [1, 3600]");
  d.settle = read_settle(c);
  d.fill_time_limit = c.positive("fill_time_limit", d.fill_time_limit);
  d.scale = c.positive("scale", d.scale);
  d.check_every = c.positive("check_every", d.check_every);
  d.axial_bins = static_cast<int>(c.integer("axial_bins", d.axial_bins));
  if (d.axial_bins < 1 || d.axial_bins > 1000) c.fail("axial_bins", "must be in [1, 1000]");
  const ConfigNode sf = c.sub("surface");
  sf.allow({"cell", "threshold", "central_fraction"});
  d.surface.cell = sf.positive("cell", 0.0);
  d.surface.threshold = sf.positive("threshold", d.surface.threshold);
  d.surface.central_fraction = sf.positive("central_fraction", d.surface.central_fraction);
  if (d.surface.threshold >= 1) sf.fail("threshold", "is a fraction of the bed's solid fraction, below 1");
  if (d.surface.central_fraction > 1) sf.fail("central_fraction", "is a fraction of the radius, at most 1");
  return d;
}

DrumSurface measure_drum_surface(const std::vector<Sphere>& spheres, const std::vector<double>& volume, double R,
                                 double length, const DrumSurfaceSpec& spec) {
  DrumSurface out;
  double h = spec.cell;
  if (!(h > 0))  // as documented: twice the largest element diameter
    for (const auto& s : spheres) h = std::max(h, 4 * s.radius);
  if (!(h > 0)) return out;
  const int n = std::max(1, static_cast<int>(std::ceil(2 * R / h)));
  std::vector<double> phi(static_cast<std::size_t>(n) * n, 0.0);  // [ix * n + iz]
  auto index = [&](double v) { return std::clamp(static_cast<int>(std::floor((v + R) / h)), 0, n - 1); };
  for (std::size_t k = 0; k < spheres.size(); ++k)
    phi[index(spheres[k].centre.x()) * n + index(spheres[k].centre.z())] += volume[k] / (h * h * length);
  auto centre = [&](int i) { return -R + (i + 0.5) * h; };
  std::vector<double> inside;  // cells wholly inside the drum, with solid in them
  for (int ix = 0; ix < n; ++ix)
    for (int iz = 0; iz < n; ++iz) {
      const double fx = std::abs(centre(ix)) + 0.5 * h, fz = std::abs(centre(iz)) + 0.5 * h;
      if (fx * fx + fz * fz <= R * R && phi[ix * n + iz] > 0) inside.push_back(phi[ix * n + iz]);
    }
  if (inside.size() < 4) return out;
  std::sort(inside.begin(), inside.end());
  const double thr = spec.threshold * inside[static_cast<std::size_t>(0.9 * (inside.size() - 1))];
  LineFit fit;
  for (int ix = 0; ix < n; ++ix) {
    const double x = centre(ix);
    if (std::abs(x) > spec.central_fraction * R) continue;
    for (int iz = n - 1; iz >= 0; --iz) {  // down from the top: the first cell of the bed
      const double p = phi[ix * n + iz];
      if (p < thr) continue;
      const double above = iz + 1 < n ? phi[ix * n + iz + 1] : 0.0;
      const double z = centre(iz) + h * (p - thr) / (p - above);  // the threshold between the two centres
      out.x.push_back(x), out.z.push_back(z);
      fit.add(x, z);
      break;
    }
  }
  if (out.x.size() < 3) return out;
  out.slope = fit.slope();
  out.intercept = fit.intercept();
  out.r2 = fit.r2();
  out.valid = std::isfinite(out.slope);
  out.angle_deg = std::atan(std::abs(out.slope)) * 180 / std::numbers::pi;
  return out;
}

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

double radius_of(const DrumSetup& d) { return 0.5 * d.diameter; }
/// The drum's angular velocity [rad/s] (sign: about +y) and the time of one turn [s].
double omega_of(const DrumSetup& d) { return d.rpm / 60 * kTwoPi; }
double period_of(const DrumSetup& d) { return kTwoPi / std::abs(omega_of(d)); }

/// The feed's amounts scaled so that its solid volume is fill × the drum's × the bed's
/// solid fraction (their proportions kept).
Feed filled_feed(const Scenario& s, const DrumSetup& d) {
  Feed feed = d.feed;
  if (!(d.fill > 0)) return feed;
  const double R = radius_of(d), want = d.fill * std::numbers::pi * R * R * d.length * d.fill_solid_fraction;
  double given = 0;
  for (const auto& f : feed)
    given += f.count_mode() ? f.count * s.shapes[f.shape].volume * f.size.mean_cube()
                            : f.total_mass / s.materials.material(f.material).density;
  for (auto& f : feed) {
    if (f.count_mode()) {
      f.count = std::max(1L, std::lround(f.count * want / given));
    } else {
      f.total_mass *= want / given;
    }
  }
  return feed;
}

Scenario drum_scenario(Scenario sc, const DrumSetup& d) {
  scale_shapes(sc, d.scale);
  const double R = radius_of(d);
  Wall mantle;
  mantle.kind = Wall::Kind::cylinder;
  mantle.name = "drum";
  mantle.normal = Eigen::Vector3d::UnitY();
  mantle.radius = R;
  mantle.material = d.material;
  sc.walls.push_back(mantle);
  for (int end = 0; end < 2; ++end) {
    Wall w;
    w.kind = Wall::Kind::plane;
    w.name = end == 0 ? "end_front" : "end_back";
    w.point = {0, end == 0 ? 0.0 : d.length, 0};
    w.normal = {0, end == 0 ? 1.0 : -1.0, 0};
    w.material = d.end_material;
    sc.walls.push_back(w);
  }
  const double a = 0.95 * R / std::sqrt(2.0);
  add_feed(sc, filled_feed(sc, d), Eigen::AlignedBox3d(Eigen::Vector3d(-a, 0, -a), Eigen::Vector3d(a, d.length, a)),
           Eigen::Vector3d::Zero());
  sc.domain = Eigen::AlignedBox3d(Eigen::Vector3d(-R - 0.01, -0.01, -R - 0.01), Eigen::Vector3d(R + 0.01, d.length + 0.01, R + 0.01));
  sc.duration = d.fill_time_limit + d.revolutions * period_of(d);
  sc.check();
  return sc;
}

/// The walls that turn: the mantle and (unless held still) the end walls, the last walls added.
std::vector<int> turning_walls(const Scenario& s, const DrumSetup& d) {
  const int mantle = static_cast<int>(s.walls.size()) - 3;
  if (!d.end_walls_turn) return {mantle};
  return {mantle, mantle + 1, mantle + 2};
}

dem::Motion turning(double start, double omega) {
  dem::Motion m;
  m.spin.axis = Eigen::Vector3d::UnitY();
  m.spin.rate = {{{start, omega}}};
  return m;
}

/// The bed's state now: the free surface and each material's mixing.
DrumSample sample_drum(const Simulation& sim, const DrumSetup& d, double cell, double start) {
  const ElementData ed = element_data(sim);
  const auto& e = sim.elements();
  const auto& b = sim.bodies();
  const double R = radius_of(d);
  DrumSample s;
  s.time = sim.time() - start;
  DrumSurfaceSpec spec = d.surface;
  spec.cell = cell;
  s.surface = measure_drum_surface(ed.spheres, ed.volume, R, d.length, spec);
  // The circulation's centre: the middle of the surface's chord (the foot of the
  // perpendicular from the axis), else the bed's centre of mass.
  Eigen::Vector2d c(0, 0);
  double mass = 0;
  for (std::size_t k = 0; k < ed.spheres.size(); ++k)
    c += ed.mass[k] * Eigen::Vector2d(ed.spheres[k].centre.x(), ed.spheres[k].centre.z()), mass += ed.mass[k];
  if (mass > 0) c /= mass;
  if (s.surface.valid) {
    const double a = s.surface.intercept, k = s.surface.slope;
    c = Eigen::Vector2d(-a * k, a) / (1 + k * k);
  }
  const int nm = static_cast<int>(sim.scenario().materials.size());
  std::vector<double> m_k(nm, 0), mr_k(nm, 0), bins(static_cast<std::size_t>(d.axial_bins) * (nm + 1), 0.0);
  double mr = 0;
  for (std::size_t k = 0; k < ed.spheres.size(); ++k) {
    const int mat = b.material[e.body[k]];
    const Eigen::Vector3d& x = ed.spheres[k].centre;
    const double rho = (Eigen::Vector2d(x.x(), x.z()) - c).norm();
    m_k[mat] += ed.mass[k], mr_k[mat] += ed.mass[k] * rho, mr += ed.mass[k] * rho;
    const int bin = std::clamp(static_cast<int>(std::floor(x.y() / d.length * d.axial_bins)), 0, d.axial_bins - 1);
    bins[bin * (nm + 1) + mat] += ed.mass[k];
    bins[bin * (nm + 1) + nm] += ed.mass[k];
  }
  for (int mat = 0; mat < nm; ++mat) {
    if (!(m_k[mat] > 0)) continue;
    DrumMixing mx;
    mx.mass_fraction = m_k[mat] / mass;
    mx.radial_index = mr > 0 ? (mr_k[mat] / m_k[mat]) / (mr / mass) : 1.0;
    std::vector<double> conc;
    for (int bin = 0; bin < d.axial_bins; ++bin)
      if (bins[bin * (nm + 1) + nm] > 0) conc.push_back(bins[bin * (nm + 1) + mat] / bins[bin * (nm + 1) + nm]);
    const MeanSd ms = mean_sd(conc);
    mx.axial_cov = ms.mean > 0 ? ms.sd / ms.mean : 0.0;
    s.materials[sim.scenario().materials.material(mat).name] = mx;
  }
  return s;
}

nlohmann::json sample_json(const DrumSample& s, double period) {
  nlohmann::json mats = nlohmann::json::object();
  for (const auto& [name, m] : s.materials)
    mats[name] = {{"axial_cov", m.axial_cov}, {"radial_index", m.radial_index}, {"mass_fraction", m.mass_fraction}};
  return {{"time", s.time},
          {"revolutions", s.time / period},
          {"surface_valid", s.surface.valid},
          {"angle_deg", s.surface.angle_deg},
          {"slope", s.surface.slope},
          {"intercept", s.surface.intercept},
          {"r2", s.surface.r2},
          {"materials", mats}};
}

DrumSample sample_from_json(const nlohmann::json& j) {
  DrumSample s;
  s.time = j.at("time").get<double>();
  s.surface.valid = j.at("surface_valid").get<bool>();
  s.surface.angle_deg = j.at("angle_deg").get<double>();
  s.surface.slope = j.at("slope").get<double>();
  s.surface.intercept = j.at("intercept").get<double>();
  s.surface.r2 = j.at("r2").get<double>();
  for (const auto& [name, m] : j.at("materials").items())
    s.materials[name] = {m.at("axial_cov").get<double>(), m.at("radial_index").get<double>(), m.at("mass_fraction").get<double>()};
  return s;
}

/// drum.png (angle per sample), drum_section.png (the final cross-section: element centres
/// by material, the column surface points and the fit), drum_segregation.png (two or more
/// materials: radial index and axial CoV per sample).
void plot_drum(const std::filesystem::path& dir, const DrumResult& r, const DrumSurface& last, const Simulation& sim,
               const std::vector<Sphere>& spheres) {
  plot::Figure f;
  f.title = fmt::format("drum at {:.3g} rpm: dynamic angle {:.2f} +- {:.2f} deg over {} samples", r.rpm, r.dynamic_angle_deg,
                        r.dynamic_angle_sd, r.steady_samples);
  f.x_label = "revolutions since the drum started turning";
  f.y_label = "free-surface angle [deg]";
  plot::Series a;
  a.label = "angle of the fitted free surface";
  for (const auto& s : r.samples)
    if (s.surface.valid) a.x.push_back(s.time / r.period), a.y.push_back(s.surface.angle_deg);
  f.series.push_back(a);
  plot::write_png(dir / "drum.png", f);

  plot::Figure x;
  x.title = "final cross-section: element centres by material, surface points and the fitted line";
  x.x_label = "x [mm]";
  x.y_label = "z [mm]";
  const auto& mats = sim.scenario().materials;
  std::vector<plot::Series> by_material(mats.size());
  for (std::size_t m = 0; m < mats.size(); ++m)
    by_material[m].label = mats.material(static_cast<int>(m)).name + " element centres (along the axis)",
    by_material[m].colour = std::array<int, 5>{8, 6, 3, 5, 7}[m % 5];  // not the surface's 2 or the fit's 4
  const std::size_t stride = std::max<std::size_t>(1, spheres.size() / 4000);
  for (std::size_t k = 0; k < spheres.size(); k += stride) {
    plot::Series& p = by_material[sim.bodies().material[sim.elements().body[k]]];
    p.x.push_back(spheres[k].centre.x() * 1e3), p.y.push_back(spheres[k].centre.z() * 1e3);
  }
  for (auto& p : by_material)
    if (!p.x.empty()) x.series.push_back(std::move(p));
  plot::Series surf, fit;
  surf.label = "surface per column";
  surf.colour = 2;
  for (std::size_t k = 0; k < last.x.size(); ++k) surf.x.push_back(last.x[k] * 1e3), surf.y.push_back(last.z[k] * 1e3);
  x.series.push_back(surf);
  if (last.valid && !last.x.empty()) {
    fit.style = plot::Series::Style::line;
    fit.colour = 4;
    fit.label = fmt::format("fit: {:.2f} deg, R2 {:.3f}", last.angle_deg, last.r2);
    for (double xe : {last.x.front(), last.x.back()}) fit.x.push_back(xe * 1e3), fit.y.push_back((last.intercept + last.slope * xe) * 1e3);
    x.series.push_back(fit);
  }
  plot::write_png(dir / "drum_section.png", x);

  if (r.samples.empty() || r.samples.front().materials.size() < 2) return;
  plot::Figure g;
  g.title = "segregation over time: radial index (solid) and axial CoV (dashed) per material";
  g.x_label = "revolutions";
  g.y_label = "radial index [-] / axial CoV [-]";
  int colour = 2;
  for (const auto& [name, m0] : r.samples.front().materials) {
    plot::Series ri, ax;
    ri.style = plot::Series::Style::line, ax.style = plot::Series::Style::dashed;
    ri.colour = ax.colour = colour++;
    ri.label = name + " radial index", ax.label = name + " axial CoV";
    for (const auto& s : r.samples) {
      const auto it = s.materials.find(name);
      if (it == s.materials.end()) continue;
      ri.x.push_back(s.time / r.period), ri.y.push_back(it->second.radial_index);
      ax.x.push_back(s.time / r.period), ax.y.push_back(it->second.axial_cov);
    }
    g.series.push_back(ri);
    g.series.push_back(ax);
  }
  plot::write_png(dir / "drum_segregation.png", g);
}

}  // namespace

DrumResult run_drum(const Scenario& scenario, const DrumSetup& d, const RunControl& rc) {
  const ThreadScope threads(rc.threads);
  Scenario sc = drum_scenario(scenario, d);
  const double omega = omega_of(d), period = period_of(d);
  const double cell = d.surface.cell > 0 ? d.surface.cell : 2 * largest_element_diameter(sc);
  const std::vector<int> turn = turning_walls(sc, d);
  double start = -1;  // when the drum started turning (< 0: still filling)
  bool settled = false;
  // A checkpoint made after the start belongs to the turning drum: its scenario has the motion.
  const auto state_file = rc.out_dir ? lab_checkpoint_files(*rc.out_dir, "drum").state : std::filesystem::path();
  if (rc.resume && !state_file.empty() && std::filesystem::exists(state_file)) {
    const nlohmann::json st = read_json_file(state_file);
    start = st.value("rotation_start", -1.0);
    if (start >= 0)
      for (int w : turn) sc.walls[w].motion = turning(start, omega);
  }
  Simulation sim(std::move(sc));
  SettleTracker settle{d.settle};
  std::vector<DrumSample> samples;
  const Checkpointing ck = lab_checkpoints(sim, rc, "drum", [&] {
    nlohmann::json s = nlohmann::json::array();
    for (const auto& x : samples) s.push_back(sample_json(x, period));
    return nlohmann::json{{"rotation_start", start}, {"settled", settled}, {"settle_since", settle.since}, {"samples", s}};
  });
  if (rc.resume) {
    const nlohmann::json st = resume_lab_run(sim, rc, "drum");
    settle.since = st.at("settle_since").get<double>();
    settled = st.at("settled").get<bool>();
    for (const auto& x : st.at("samples")) samples.push_back(sample_from_json(x));
  }
  const double every = period / d.samples_per_revolution, half = 0.5 * sim.dt();
  auto check = [&] {
    if (start < 0) {
      settled = settle.update(sim.time(), rms_speed(sim), sim.factories_done());
      if (!settled && sim.time() < d.fill_time_limit - half) return false;
      start = sim.time();
      for (int w : turn) sim.set_wall_motion(w, turning(start, omega));
      if (!settled)
        log::warn("drum: turning at the fill_time_limit {} s, before the bed settled{}", d.fill_time_limit,
                  sim.factories_done() ? "" : " (the feed is not all in)");
      return false;
    }
    if (sim.time() - start >= (samples.size() + 1) * every - half) samples.push_back(sample_drum(sim, d, cell, start));
    return sim.time() - start >= d.revolutions * period - half;
  };
  RunControl shown = rc;  // progress says which phase the drum is in
  if (rc.progress)
    shown.progress = [&](const Progress& p) {
      Progress q = p;
      q.label = start < 0 ? std::string("drum (filling)")
                          : fmt::format("drum (turn {:.2f} of {:.3g})", (sim.time() - start) / period, d.revolutions);
      rc.progress(q);
    };
  run_checked(sim, d.check_every, sim.scenario().duration, shown, "drum", check, ck);
  ck.save_now();

  DrumResult r;
  r.seed = sim.scenario().seed;
  r.diameter = d.diameter, r.length = d.length, r.rpm = d.rpm, r.period = period, r.scale = d.scale;
  r.rotation_start = start;
  r.settled_before_turning = settled;
  r.samples = samples;
  std::vector<double> steady;
  for (const auto& s : samples)
    if (s.surface.valid && s.time >= d.warmup_revolutions * period - half) steady.push_back(s.surface.angle_deg);
  const MeanSd ms = mean_sd(steady);
  r.steady_samples = static_cast<int>(steady.size());
  r.dynamic_angle_deg = steady.empty() ? std::nan("") : ms.mean;
  r.dynamic_angle_sd = steady.empty() ? std::nan("") : ms.sd;
  const ElementData ed = element_data(sim);
  double solid = 0;
  for (std::size_t k = 0; k < ed.spheres.size(); ++k) r.mass += ed.mass[k], solid += ed.volume[k];
  const double R = radius_of(d);
  r.fill_fraction = solid / (std::numbers::pi * R * R * d.length);
  r.lost = sim.stats().lost;
  r.run = run_summary(sim);
  if (rc.out_dir) {
    write_final_state(*rc.out_dir, sim);
    DrumSurfaceSpec spec = d.surface;
    spec.cell = cell;
    plot_drum(*rc.out_dir, r, measure_drum_surface(ed.spheres, ed.volume, R, d.length, spec), sim, ed.spheres);
  }
  log::info("drum: {:.3g} rpm, dynamic angle {:.2f} ± {:.2f} deg ({} samples after {:.3g} warm-up turns), solid {:.3f} of the "
            "drum, {} lost", d.rpm, r.dynamic_angle_deg, r.dynamic_angle_sd, r.steady_samples, d.warmup_revolutions,
            r.fill_fraction, r.lost);
  return r;
}

nlohmann::json to_json(const DrumResult& r) {
  nlohmann::json s = nlohmann::json::array();
  for (const auto& x : r.samples) s.push_back(sample_json(x, r.period));
  return {{"test", "drum"},
          {"seed", r.seed},
          {"scale", r.scale},
          {"drum", {{"diameter", r.diameter}, {"length", r.length}}},
          {"rpm", r.rpm},
          {"period", r.period},
          {"rotation_start", r.rotation_start},
          {"settled_before_turning", r.settled_before_turning},
          {"mass", r.mass},
          {"fill_fraction_solid", r.fill_fraction},
          {"dynamic_angle_deg", optional_json(std::isfinite(r.dynamic_angle_deg) ? std::optional<double>(r.dynamic_angle_deg)
                                                                                  : std::nullopt)},
          {"dynamic_angle_sd_deg", optional_json(std::isfinite(r.dynamic_angle_sd) ? std::optional<double>(r.dynamic_angle_sd)
                                                                                    : std::nullopt)},
          {"steady_samples", r.steady_samples},
          {"samples", s},
          {"lost", r.lost},
          {"run", to_json(r.run)},
          {"units", {{"lengths", "m"}, {"angles", "deg"}, {"time", "s"}, {"rpm", "1/min"}, {"mass", "kg"}}}};
}

}  // namespace pb::lab
