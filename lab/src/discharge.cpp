// discharge: fill the funnel with its outlet closed by a gate, let it settle, slide the gate
// away and time the emptying.
#include "pb/lab/discharge.hpp"

#include <fmt/format.h>

#include <cmath>

#include "lab_common.hpp"
#include "lab_plots.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/log.hpp"
#include "pb/dem/scenario_reader.hpp"
#include "pb/lab/line_fit.hpp"
#include "pb/lab/outlet_counter.hpp"

namespace pb::lab {

DischargeSetup read_discharge_setup(const ConfigNode& c, const Scenario& s) {
  c.allow({"funnel", "fill", "feed_height", "scale", "settle", "max_time", "fill_time", "check_every"});
  const ConfigNode fc = c.sub("funnel");
  BoxSpec nominal;  // the funnel stands over the centre of the study's box footprint
  nominal.height = fc.number("outlet_height", 0.1);
  DischargeSetup d;
  d.funnel = read_funnel(fc, nominal);
  d.material = dem::material_ref(fc, "material", s);
  d.fill = read_feed(c, "fill", s);
  d.feed_height = c.positive("feed_height", 0.0);
  d.scale = c.positive("scale", 1.0);
  d.settle = read_settle(c);
  d.max_time = c.positive("max_time", d.max_time);
  d.fill_time = c.positive("fill_time", d.fill_time);
  d.check_every = c.positive("check_every", d.check_every);
  return d;
}

namespace {

/// Phase 1's scenario: the funnel, the closed gate (the last wall) and the fill.
Scenario fill_scenario(Scenario sc, const DischargeSetup& d) {
  scale_shapes(sc, d.scale);
  const double dmax = largest_element_diameter(sc);
  const FunnelSpec& f = d.funnel;
  add_funnel_wall(sc, f, d.material);
  // The gate: a square plate just under the outlet, slid away along +x at 1 m/s to open.
  Wall gate;
  gate.kind = Wall::Kind::mesh;
  gate.name = "gate";
  gate.material = d.material;
  const double g = 1.5 * f.outlet_diameter;
  gate.mesh = rectangle_mesh({f.axis.x() - g, f.axis.y() - g, f.outlet_height - 0.05 * dmax}, {0, 2 * g, 0}, {2 * g, 0, 0});
  sc.walls.push_back(gate);
  add_feed(sc, d.fill, funnel_feed_region(f, d.feed_height > 0 ? d.feed_height : 0.3 * f.cone_height()),
           Eigen::Vector3d::Zero());
  sc.domain = Eigen::AlignedBox3d(
      Eigen::Vector3d(f.axis.x() - f.top_diameter, f.axis.y() - f.top_diameter, f.outlet_height - 0.05),
      Eigen::Vector3d(f.axis.x() + f.top_diameter, f.axis.y() + f.top_diameter, f.top_z() + 0.05));
  sc.duration = d.fill_time;
  sc.check();
  return sc;
}

/// Steady mass flow: least-squares line of m(t) between 20 % and 80 % of the discharged mass.
void fit_steady_rate(DischargeResult& r) {
  LineFit fit;
  for (std::size_t k = 0; k < r.curve_time.size(); ++k) {
    const double m = r.curve_mass[k];
    if (m < 0.2 * r.discharged_mass || m > 0.8 * r.discharged_mass) continue;
    if (fit.n == 0) r.rate_window[0] = r.curve_time[k];
    r.rate_window[1] = r.curve_time[k];
    fit.add(r.curve_time[k], m);
  }
  if (fit.n < 3) return;
  r.mass_flow_rate = fit.slope();
  r.rate_intercept = fit.intercept();
}

}  // namespace

DischargeResult run_discharge(const Scenario& scenario, const DischargeSetup& d, const RunControl& rc) {
  const ThreadScope threads(rc.threads);
  Scenario phase1 = fill_scenario(scenario, d);
  Scenario phase2 = phase1;
  DischargeResult r;
  SettleTracker settle{d.settle};
  Simulation fill(std::move(phase1));
  r.fill_settled = run_checked(fill, d.check_every, d.fill_time, rc, "discharge (fill)",
                               [&] { return settle.update(fill.time(), rms_speed(fill), fill.factories_done()); }, {},
                               "series_fill", &settle);
  if (!r.fill_settled) log::warn("discharge: the fill had not settled after fill_time {} s; opening anyway", d.fill_time);
  for (double m : fill.bodies().mass) r.fill_mass += m;

  // Phase 2: the same particles, the gate sliding away from t = 0.
  phase2.factories.clear();
  phase2.particles = particles_of(fill);
  phase2.walls.back().motion.kind = dem::Motion::Kind::translate;
  phase2.walls.back().motion.velocity = {1.0, 0, 0};
  phase2.duration = d.max_time;
  Simulation sim(std::move(phase2));
  OutletCounter outlet(d.funnel.outlet_height);
  const bool emptied = run_checked(sim, d.check_every, d.max_time, rc, "discharge", [&] {
    const long above = outlet.update(sim);
    r.curve_time.push_back(sim.time());
    r.curve_mass.push_back(outlet.mass_out());
    // Jammed: nothing has left for a second while particles remain above the outlet.
    if (above > 0 && sim.time() - outlet.last_out() > 1.0) r.jammed = true;
    return above == 0 || r.jammed;
  });
  r.seed = sim.scenario().seed;
  r.discharged_mass = outlet.mass_out();
  r.last_out = outlet.last_out();
  for (std::size_t k = 0; k < r.curve_time.size() && r.first_out < 0; ++k)
    if (r.curve_mass[k] > 0) r.first_out = r.curve_time[k];
  r.emptied = emptied && !r.jammed;
  r.discharge_time = r.first_out >= 0 ? r.last_out - r.first_out : 0.0;
  fit_steady_rate(r);
  r.mean_mass_flow_rate = r.last_out > r.first_out && r.first_out >= 0 ? r.discharged_mass / r.discharge_time : 0.0;
  r.funnel = d.funnel;
  r.run = run_summary(sim);
  if (rc.out_dir) {
    write_final_state(*rc.out_dir, sim);
    std::string csv = "time [s],discharged_mass [kg]\n";
    for (std::size_t k = 0; k < r.curve_time.size(); ++k) csv += fmt::format("{:.6g},{:.6g}\n", r.curve_time[k], r.curve_mass[k]);
    write_file_atomic(*rc.out_dir / "discharge_curve.csv", csv);
    plot_discharge(*rc.out_dir, r);
  }
  log::info("discharge: {:.2f} g in {:.3f} s, steady rate {:.2f} g/s{}", r.discharged_mass * 1e3, r.discharge_time,
            r.mass_flow_rate * 1e3, r.jammed ? " (JAMMED)" : "");
  return r;
}

nlohmann::json to_json(const DischargeResult& r) {
  return {{"test", "discharge"},
          {"seed", r.seed},
          {"fill_mass", r.fill_mass},
          {"fill_settled", r.fill_settled},
          {"discharged_mass", r.discharged_mass},
          {"emptied", r.emptied},
          {"jammed", r.jammed},
          {"first_out", r.first_out},
          {"last_out", r.last_out},
          {"discharge_time", r.discharge_time},
          {"mass_flow_rate", r.mass_flow_rate},
          {"mean_mass_flow_rate", r.mean_mass_flow_rate},
          {"mass_flow_fit", {{"intercept", r.rate_intercept}, {"t_start", r.rate_window[0]}, {"t_end", r.rate_window[1]}}},
          {"funnel", funnel_json(r.funnel)},
          {"run", to_json(r.run)},
          {"units", {{"lengths", "m"}, {"mass", "kg"}, {"mass_flow_rate", "kg/s"}, {"time", "s"}}}};
}

}  // namespace pb::lab
