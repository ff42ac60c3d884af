// pack: pour into a cylinder from a set height; bulk density in a core region away from
// the walls and by total mass over the filled volume.
#include "pb/lab/pack.hpp"

#include <cmath>
#include <numbers>

#include "lab_common.hpp"
#include "pb/core/log.hpp"
#include "pb/dem/scenario_reader.hpp"

namespace pb::lab {

PackSetup read_pack_setup(const ConfigNode& c, const Scenario& s) {
  c.allow({"cylinder", "feed", "pour_height", "feed_thickness", "scale", "settle", "max_time", "core_margin",
           "check_every"});
  const ConfigNode cyl = c.sub("cylinder");
  cyl.allow({"diameter", "height", "material"});
  PackSetup p;
  p.diameter = cyl.positive("diameter", p.diameter);
  p.height = cyl.positive("height", p.height);
  p.material = dem::material_ref(cyl, "material", s);
  p.feed = read_feed(c, "feed", s);
  p.pour_height = c.positive("pour_height", 0.0);
  p.feed_thickness = c.positive("feed_thickness", 0.0);
  p.scale = c.positive("scale", 1.0);
  p.settle = read_settle(c);
  p.max_time = c.positive("max_time", p.max_time);
  p.check_every = c.positive("check_every", p.check_every);
  p.core_margin = c.positive("core_margin", 0.0);
  return p;
}

namespace {

Scenario pack_scenario(Scenario sc, const PackSetup& p) {
  const double R = 0.5 * p.diameter;
  scale_shapes(sc, p.scale);
  const double pour = p.pour_height > 0 ? p.pour_height : p.height;
  const double thick = p.feed_thickness > 0 ? p.feed_thickness : 0.3 * R;
  Wall floor;
  floor.kind = Wall::Kind::plane;
  floor.name = "floor";
  floor.material = p.material;
  sc.walls.push_back(floor);
  Wall side;
  side.kind = Wall::Kind::cylinder;
  side.name = "cylinder";
  side.point = Eigen::Vector3d::Zero();
  side.normal = Eigen::Vector3d::UnitZ();
  side.radius = R;
  side.material = p.material;
  sc.walls.push_back(side);
  const double a = 0.9 * R / std::sqrt(2.0);
  add_feed(sc, p.feed, Eigen::AlignedBox3d(Eigen::Vector3d(-a, -a, pour - thick), Eigen::Vector3d(a, a, pour)),
           Eigen::Vector3d::Zero());
  sc.domain = Eigen::AlignedBox3d(Eigen::Vector3d(-R - 0.01, -R - 0.01, -0.01), Eigen::Vector3d(R + 0.01, R + 0.01, pour + 0.05));
  sc.duration = p.max_time;
  sc.check();
  return sc;
}

}  // namespace

PackResult run_pack(const Scenario& scenario, const PackSetup& p, const RunControl& rc) {
  const ThreadScope threads(rc.threads);
  Simulation sim(pack_scenario(scenario, p));
  SettleTracker settle{p.settle};
  bool finished = false;  // settled: a resumed finished run only measures again
  const Checkpointing ck = lab_checkpoints(sim, rc, "pack", [&] {
    return nlohmann::json{{"settle_since", settle.since}, {"finished", finished}};
  });
  if (rc.resume) {
    const auto st = resume_lab_run(sim, rc, "pack");
    settle.since = st.at("settle_since").get<double>();
    finished = st.value("finished", false);
  }
  PackResult r;
  r.settled = finished || run_checked(sim, p.check_every, p.max_time, rc, "pack",
                          [&] { return settle.update(sim.time(), rms_speed(sim), sim.factories_done()); }, ck, "series",
                          &settle);
  finished = r.settled;
  ck.save_now();
  if (!r.settled) log::warn("pack: stopped at max_time {} s before the bed settled", p.max_time);

  const double R = 0.5 * p.diameter, d = largest_element_diameter(sim.scenario());
  const ElementData ed = element_data(sim);
  r.seed = sim.scenario().seed;
  r.scale = p.scale;
  r.diameter = p.diameter;
  r.height = p.height;
  r.fill_height = fill_height(ed.spheres, R - 2 * d, 2 * d);
  r.core_region = cylinder_core(R, r.fill_height, p.core_margin > 0 ? p.core_margin : 3 * d, "pack (pack.core_margin)");
  r.core = measure_packing(ed.spheres, ed.mass, ed.volume, r.core_region);
  Region whole;
  whole.kind = Region::Kind::cylinder;
  whole.radius = R;
  whole.z0 = 0;
  whole.z1 = p.height;
  const Packing all = measure_packing(ed.spheres, ed.mass, ed.volume, whole);
  const double filled = std::numbers::pi * R * R * r.fill_height;
  r.mass = all.mass;
  r.bulk_density_total = all.mass / filled;
  r.solid_fraction_total = all.solid_volume / filled;
  r.run = run_summary(sim);
  if (rc.out_dir) write_final_state(*rc.out_dir, sim);
  log::info("pack: bulk density {:.1f} kg/m³ in the core (solid fraction {:.4f}), {:.1f} kg/m³ overall, fill {:.1f} mm",
            r.core.bulk_density, r.core.solid_fraction, r.bulk_density_total, r.fill_height * 1e3);
  return r;
}

nlohmann::json to_json(const PackResult& r) {
  return {{"test", "pack"},
          {"seed", r.seed},
          {"settled", r.settled},
          {"scale", r.scale},
          {"fill_height", r.fill_height},
          {"core",
           {{"radius", r.core_region.radius}, {"z0", r.core_region.z0}, {"z1", r.core_region.z1},
            {"bulk_density", r.core.bulk_density}, {"solid_fraction", r.core.solid_fraction}, {"mass", r.core.mass}}},
          {"bulk_density_core", r.core.bulk_density},
          {"solid_fraction_core", r.core.solid_fraction},
          {"bulk_density_total", r.bulk_density_total},
          {"solid_fraction_total", r.solid_fraction_total},
          {"mass", r.mass},
          {"cylinder", {{"diameter", r.diameter}, {"height", r.height}}},
          {"run", to_json(r.run)},
          {"units", {{"lengths", "m"}, {"mass", "kg"}, {"density", "kg/m^3"}, {"time", "s"}}}};
}

}  // namespace pb::lab
