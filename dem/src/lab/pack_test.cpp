// powderbench pack — pour into a cylinder from a set height; bulk density in a core region
// away from the walls and by total mass over the filled volume.
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "lab_common.hpp"
#include "pb/core/error.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/log.hpp"
#include "pb/dem/lab/packing.hpp"

namespace pb::dem::lab {

nlohmann::json run_pack(const std::filesystem::path& config, const LabOptions& o) {
  auto [sc, c] = load_lab_config(config, "pack", o);
  c.allow({"cylinder", "feed", "pour_height", "feed_thickness", "scale", "settle", "max_time", "core_margin",
           "check_every"});
  const Cfg cyl = c.sub("cylinder");
  cyl.allow({"diameter", "height", "material"});
  const double R = 0.5 * cyl.positive("diameter", 0.05), H = cyl.positive("height", 0.1);
  const int mat = material_index(sc, cyl.text("material"), cyl, "material");
  const double scale = c.positive("scale", 1.0);
  scale_shapes(sc, scale);
  const double d = largest_element_diameter(sc);
  const double pour = c.positive("pour_height", H), thick = c.positive("feed_thickness", 0.3 * R);
  Wall floor;
  floor.kind = Wall::Kind::plane;
  floor.name = "floor";
  floor.material = mat;
  sc.walls.push_back(floor);
  Wall side;
  side.kind = Wall::Kind::cylinder;
  side.name = "cylinder";
  side.point = Eigen::Vector3d::Zero();
  side.normal = Eigen::Vector3d::UnitZ();
  side.radius = R;
  side.material = mat;
  sc.walls.push_back(side);
  const double a = 0.9 * R / std::sqrt(2.0);
  add_feed(sc, c, "feed", Eigen::AlignedBox3d(Eigen::Vector3d(-a, -a, pour - thick), Eigen::Vector3d(a, a, pour)),
           Eigen::Vector3d::Zero());
  sc.domain = Eigen::AlignedBox3d(Eigen::Vector3d(-R - 0.01, -R - 0.01, -0.01), Eigen::Vector3d(R + 0.01, R + 0.01, pour + 0.05));
  const double max_time = c.positive("max_time", 5.0);
  SettleTracker settle = settle_tracker(c);
  sc.duration = max_time;
  sc.check();
  Simulation sim(std::move(sc));
  const Checkpointing ck = lab_checkpoints(sim, o, "pack", [&] { return nlohmann::json{{"settle_since", settle.since}}; });
  if (o.resume) settle.since = resume_lab_run(sim, o, "pack").at("settle_since").get<double>();
  const bool settled = run_checked(sim, c.positive("check_every", 1e-3), max_time, o.progress, "pack",
                                   [&] { return settle.update(sim.time(), rms_speed(sim), sim.factories_done()); }, ck);
  ck.save();
  if (!settled) log::warn("pack: stopped at max_time {} s before the bed settled", max_time);

  const ElementData ed = element_data(sim);
  const double h = fill_height(ed.spheres, R - 2 * d, 2 * d);
  const Region core = cylinder_core(R, h, c.positive("core_margin", 3 * d), config.string() + ": pack (pack.core_margin)");
  const Packing pc = measure_packing(ed.spheres, ed.mass, ed.volume, core);
  Region whole;
  whole.kind = Region::Kind::cylinder;
  whole.radius = R;
  whole.z0 = 0;
  whole.z1 = H;
  const Packing all = measure_packing(ed.spheres, ed.mass, ed.volume, whole);
  const double filled = std::numbers::pi * R * R * h;
  nlohmann::json r = {{"test", "pack"},
                      {"config", config.string()},
                      {"seed", sim.scenario().seed},
                      {"settled", settled},
                      {"scale", scale},
                      {"fill_height", h},
                      {"core", {{"radius", core.radius}, {"z0", core.z0}, {"z1", core.z1}, {"bulk_density", pc.bulk_density},
                                {"solid_fraction", pc.solid_fraction}, {"mass", pc.mass}}},
                      {"bulk_density_core", pc.bulk_density},
                      {"solid_fraction_core", pc.solid_fraction},
                      {"bulk_density_total", all.mass / filled},
                      {"solid_fraction_total", all.solid_volume / filled},
                      {"mass", all.mass},
                      {"cylinder", {{"diameter", 2 * R}, {"height", H}}},
                      {"run", run_json(sim)}};
  write_final_state(o.out_dir, sim);
  write_report(o.out_dir, "pack", r);
  log::info("pack: bulk density {:.1f} kg/m³ in the core (solid fraction {:.4f}), {:.1f} kg/m³ overall, fill {:.1f} mm",
            pc.bulk_density, pc.solid_fraction, all.mass / filled, h * 1e3);
  return r;
}

}  // namespace pb::dem::lab
