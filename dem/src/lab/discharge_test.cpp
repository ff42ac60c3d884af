// powderbench discharge — fill the funnel with its outlet closed by a gate, let it settle,
// slide the gate away and time the emptying: discharge time and mass flow rate.
#include <fmt/format.h>

#include <cmath>
#include <unordered_set>

#include "lab_common.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"

namespace pb::dem::lab {

nlohmann::json run_discharge(const std::filesystem::path& config, const LabOptions& o) {
  auto [sc, c] = load_lab_config(config, "discharge", o);
  c.allow({"funnel", "fill", "feed_height", "scale", "settle", "max_time", "fill_time", "check_every"});
  const Cfg fc = c.sub("funnel");
  BoxSpec nominal;  // the funnel stands over the centre of the study's box footprint
  nominal.height = fc.number("outlet_height", 0.1);
  const FunnelSpec funnel = read_funnel(fc, nominal);
  const int mat = material_index(sc, fc.text("material"), fc, "material");
  const double scale = c.positive("scale", 1.0);
  scale_shapes(sc, scale);
  const double d = largest_element_diameter(sc);
  add_funnel_wall(sc, funnel, mat);
  // The gate: a square plate just under the outlet, slid away along +x at 1 m/s to open.
  Wall gate;
  gate.kind = Wall::Kind::mesh;
  gate.name = "gate";
  gate.material = mat;
  const double g = 1.5 * funnel.outlet_diameter;
  gate.mesh = rectangle_mesh({funnel.axis.x() - g, funnel.axis.y() - g, funnel.outlet_height - 0.05 * d}, {0, 2 * g, 0},
                             {2 * g, 0, 0});
  sc.walls.push_back(gate);
  add_feed(sc, c, "fill", funnel_feed_region(funnel, c.positive("feed_height", 0.3 * funnel.cone_height())),
           Eigen::Vector3d::Zero());
  const double top = funnel.top_z();
  sc.domain = Eigen::AlignedBox3d(Eigen::Vector3d(funnel.axis.x() - funnel.top_diameter, funnel.axis.y() - funnel.top_diameter,
                                                  funnel.outlet_height - 0.05),
                                  Eigen::Vector3d(funnel.axis.x() + funnel.top_diameter, funnel.axis.y() + funnel.top_diameter,
                                                  top + 0.05));
  const double max_time = c.positive("max_time", 10.0), check_dt = c.positive("check_every", 1e-3);
  const double fill_time = c.positive("fill_time", 5.0);
  SettleTracker settle = settle_tracker(c);
  sc.duration = fill_time;
  sc.check();
  Scenario phase2 = sc;

  // Phase 1: fill with the gate closed.
  Simulation fill(std::move(sc));
  const bool filled = run_checked(fill, check_dt, fill_time, o.progress, "discharge (fill)",
                                  [&] { return settle.update(fill.time(), rms_speed(fill), fill.factories_done()); });
  if (!filled) log::warn("discharge: the fill had not settled after fill_time {} s; opening anyway", fill_time);
  double fill_mass = 0;
  for (double m : fill.bodies().mass) fill_mass += m;

  // Phase 2: the same particles, the gate sliding away from t = 0.
  phase2.factories.clear();
  phase2.particles = particles_of(fill);
  phase2.walls.back().motion.kind = Motion::Kind::translate;
  phase2.walls.back().motion.velocity = {1.0, 0, 0};
  phase2.duration = max_time;
  Simulation sim(std::move(phase2));
  std::unordered_set<long> out;
  std::vector<std::pair<double, double>> curve;  // (t, discharged mass)
  double discharged = 0, last_out = 0;
  bool jammed = false;
  const bool emptied = run_checked(sim, check_dt, max_time, o.progress, "discharge", [&] {
    const auto& b = sim.bodies();
    long above = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (b.x[i].z() >= funnel.outlet_height) ++above;
      else if (out.insert(b.id[i]).second) discharged += b.mass[i], last_out = sim.time();
    }
    curve.emplace_back(sim.time(), discharged);
    // Jammed: nothing has left for a second while particles remain above the outlet.
    if (above > 0 && sim.time() - last_out > 1.0) jammed = true;
    return above == 0 || jammed;
  });
  // Steady mass flow: least-squares slope of m(t) between 20 % and 80 % of the discharged mass.
  double first_out = -1;
  double st = 0, sm = 0, stt = 0, stm = 0;
  int n = 0;
  for (const auto& [t, m] : curve) {
    if (first_out < 0 && m > 0) first_out = t;
    if (m < 0.2 * discharged || m > 0.8 * discharged) continue;
    st += t, sm += m, stt += t * t, stm += t * m, ++n;
  }
  const double rate = n >= 3 ? (stm - st * sm / n) / (stt - st * st / n) : 0.0;
  nlohmann::json r = {{"test", "discharge"},
                      {"config", config.string()},
                      {"seed", sim.scenario().seed},
                      {"fill_mass", fill_mass},
                      {"fill_settled", filled},
                      {"discharged_mass", discharged},
                      {"emptied", emptied && !jammed},
                      {"jammed", jammed},
                      {"first_out", first_out},
                      {"last_out", last_out},
                      {"discharge_time", first_out >= 0 ? last_out - first_out : 0.0},
                      {"mass_flow_rate", rate},
                      {"mean_mass_flow_rate", last_out > first_out && first_out >= 0 ? discharged / (last_out - first_out) : 0.0},
                      {"funnel", {{"top_diameter", funnel.top_diameter}, {"outlet_diameter", funnel.outlet_diameter},
                                  {"half_angle_deg", funnel.half_angle_deg}, {"stem_length", funnel.stem_length}}},
                      {"run", run_json(sim)}};
  write_final_state(o.out_dir, sim);
  write_report(o.out_dir, "discharge", r);
  log::info("discharge: {:.2f} g in {:.3f} s, steady rate {:.2f} g/s{}", discharged * 1e3, last_out - first_out, rate * 1e3,
            jammed ? " (JAMMED)" : "");
  return r;
}

}  // namespace pb::dem::lab
