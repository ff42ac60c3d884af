// Lab tests end to end through the CLI on small systems, the study's data tables, and
// config errors.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "pb/core/csv.hpp"
#include "pb/core/error.hpp"
#include "pb/dem/scenario.hpp"
#include "pb/dem/scenario_reader.hpp"
#include "support/bead_configs.hpp"
#include "support/temp_dir.hpp"

namespace pb::dem {
namespace {

using test::kBeads2mm;

nlohmann::json read_json(const std::filesystem::path& p) { return nlohmann::json::parse(test::read_text(p)); }

TEST(LabCli, DropReproducesTheRestitution) {
  test::TempDir dir;
  test::write_text(dir / "drop.yaml", kBeads2mm + "time_step: {rayleigh_fraction: 0.05}\n"
                                                  "drop: {shape: bead, material: glass, plate_material: perspex, height: 0.05}\n");
  std::string err;
  ASSERT_EQ(test::run_cli("drop " + (dir / "drop.yaml").string() + " --no-progress -o " + (dir / "out").string(), &err), 0) << err;
  const auto r = read_json(dir / "out" / "drop.json");
  EXPECT_NEAR(r["impact_velocity"].get<double>(), std::sqrt(2 * 9.81 * 0.05), 0.002);
  EXPECT_NEAR(r["restitution"].get<double>(), 0.5, 0.01);
  EXPECT_NEAR(r["restitution_from_height"].get<double>(), 0.5, 0.01);
}

TEST(LabCli, SmallHeapConservesMassAndHasASlope) {
  test::TempDir dir;
  test::write_text(dir / "heap.yaml", kBeads2mm +
                                          "seed: 3\n"
                                          "heap:\n"
                                          "  box: {width: 0.05, depth: 0.016, height: 0.04, material: perspex}\n"
                                          "  funnel: {top_diameter: 0.035, outlet_diameter: 0.013, stem_length: 0.004, outlet_height: 0.03}\n"
                                          "  feed: [{shape: bead, material: glass, mass_rate: 0.06, total_mass: 0.006}]\n"
                                          "  settle: {speed: 0.01, time: 0.05}\n"
                                          "  max_time: 3\n");
  std::string err;
  ASSERT_EQ(test::run_cli("heap " + (dir / "heap.yaml").string() + " --no-progress -o " + (dir / "out").string(), &err), 0) << err;
  const auto r = read_json(dir / "out" / "heap.json");
  const double bead = 2500 * 4.0 / 3.0 * M_PI * 1e-9;
  const long n = r["run"]["inserted"].get<long>();
  EXPECT_EQ(n, static_cast<long>(std::floor(0.006 / bead + 1e-9)));  // the factory stops at total_mass
  EXPECT_EQ(r["run"]["lost"].get<long>(), 0);
  EXPECT_NEAR(r["heap_mass"].get<double>(), n * bead, 1e-12);  // everything ends in the box
  EXPECT_TRUE(r["settled"].get<bool>());
  // ~570 beads: fewer (190) gave slopes between 4° and 17° by seed, too few for a slope.
  EXPECT_GT(r["angle_of_repose_fit_deg"].get<double>(), 10.0);  // frictional beads form a heap ...
  EXPECT_LT(r["angle_of_repose_fit_deg"].get<double>(), 45.0);  // ... and not a column
  EXPECT_GT(r["discharge"]["discharge_time"].get<double>(), 0.0);
  EXPECT_EQ(CsvTable::read(dir / "out" / "particles_final.csv").rows(), static_cast<std::size_t>(n));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "profile.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "funnel.stl"));
}

/// The heap of `heap_section` (its `max_time: {}` filled in) run whole to 3 s in dir/whole,
/// and stopped at `stop` s in dir/split, then resumed there to 3 s; `flags` for every run.
/// The config is dir/heap.yaml.
void heap_whole_and_resumed(const test::TempDir& dir, const std::string& heap_section, double stop,
                            const std::string& flags) {
  const auto cfg = (dir / "heap.yaml").string();
  auto write = [&](double max_time) { test::write_text(cfg, kBeads2mm + fmt::format(fmt::runtime(heap_section), max_time)); };
  std::string err;
  write(3.0);
  ASSERT_EQ(test::run_cli("heap " + cfg + flags + " --no-progress -o " + (dir / "whole").string(), &err), 0) << err;
  write(stop);
  ASSERT_EQ(test::run_cli("heap " + cfg + flags + " --no-progress -o " + (dir / "split").string(), &err), 0) << err;
  write(3.0);
  ASSERT_EQ(test::run_cli("heap " + cfg + flags + " --no-progress --resume -o " + (dir / "split").string(), &err), 0) << err;
}

TEST(LabCli, HeapResumesBitForBit) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(heap_whole_and_resumed(
      dir,
      "seed: 5\n"
      "heap:\n"
      "  box: {{width: 0.05, depth: 0.016, height: 0.04, material: perspex}}\n"
      "  funnel: {{top_diameter: 0.035, outlet_diameter: 0.013, stem_length: 0.004, outlet_height: 0.03}}\n"
      "  feed: [{{shape: bead, material: glass, mass_rate: 0.03, total_mass: 0.0012}}]\n"
      "  settle: {{speed: 0.01, time: 0.05}}\n"
      "  max_time: {}\n",
      0.1234,  // "interrupted" mid-pour, off the checkpoint grid
      ""));
  const std::string cfg = (dir / "heap.yaml").string();
  EXPECT_EQ(test::read_text(dir / "whole" / "particles_final.csv"), test::read_text(dir / "split" / "particles_final.csv"));
  const auto a = read_json(dir / "whole" / "heap.json"), b = read_json(dir / "split" / "heap.json");
  EXPECT_EQ(a["angle_of_repose_deg"], b["angle_of_repose_deg"]);
  EXPECT_EQ(a["discharge"], b["discharge"]);
  EXPECT_EQ(a["outlet"], b["outlet"]);
  std::string err;
  EXPECT_EQ(test::run_cli("heap " + cfg + " --no-progress --resume -o " + (dir / "none").string(), &err), 1);
  EXPECT_NE(err.find("--resume: no checkpoint.bin"), std::string::npos) << err;
  // A state file from another time than the checkpoint (a save interrupted between the two).
  auto state = read_json(dir / "split" / "heap_state.json");
  state["time"] = 0.01;
  test::write_text(dir / "split" / "heap_state.json", state.dump());
  EXPECT_EQ(test::run_cli("heap " + cfg + " --no-progress --resume -o " + (dir / "split").string(), &err), 1);
  EXPECT_NE(err.find("are from different times"), std::string::npos) << err;
}

// The held-out case of issue 16: a heap on two threads, stopped mid-pour and resumed. 1,098
// beads: above the engine's one-thread limit and sorted in space as they are fed in.
TEST(LabCli, HeapResumesBitForBitOnTwoThreads) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(heap_whole_and_resumed(dir,
                         "seed: 5\n"
                         "heap:\n"
                         "  box: {{width: 0.08, depth: 0.016, height: 0.06, material: perspex}}\n"
                         "  funnel: false\n"
                         "  feed_region: {{min: [0.035, 0.002, 0.04], max: [0.045, 0.014, 0.058]}}\n"
                         "  feed: [{{shape: bead, material: glass, mass_rate: 0.1, total_mass: 0.0115}}]\n"
                         "  settle: {{speed: 0.01, time: 0.05}}\n"
                         "  max_time: {}\n",
                         0.2134,  // mid-pour, off the checkpoint grid
                         " --threads 2"));
  const auto a = read_json(dir / "whole" / "heap.json"), b = read_json(dir / "split" / "heap.json");
  ASSERT_GT(a["run"]["spheres"].get<long>(), 1000);
  EXPECT_EQ(a["run"]["threads"], 2);
  EXPECT_EQ(test::read_text(dir / "whole" / "particles_final.csv"), test::read_text(dir / "split" / "particles_final.csv"));
  EXPECT_EQ(a["angle_of_repose_deg"], b["angle_of_repose_deg"]);
}

TEST(LabCli, PackIsARandomPacking) {
  test::TempDir dir;
  test::write_text(dir / "pack.yaml", kBeads2mm +
                                          "pack:\n"
                                          "  cylinder: {diameter: 0.024, height: 0.04, material: perspex}\n"
                                          "  feed: [{shape: bead, material: glass, count: 700}]\n"
                                          "  pour_height: 0.025\n"
                                          "  core_margin: 0.003\n"
                                          "  settle: {speed: 0.005, time: 0.05}\n"
                                          "  max_time: 3\n");
  std::string err;
  ASSERT_EQ(test::run_cli("pack " + (dir / "pack.yaml").string() + " --no-progress -o " + (dir / "out").string(), &err), 0) << err;
  const auto r = read_json(dir / "out" / "pack.json");
  // Poured monodisperse frictional spheres: between random loose (≈0.55) and close (0.64)
  // packing in the core; lower overall because of the wall layer.
  EXPECT_GT(r["solid_fraction_core"].get<double>(), 0.50);
  EXPECT_LT(r["solid_fraction_core"].get<double>(), 0.645);
  EXPECT_LT(r["solid_fraction_total"].get<double>(), r["solid_fraction_core"].get<double>());
  EXPECT_NEAR(r["bulk_density_core"].get<double>(), 2500 * r["solid_fraction_core"].get<double>(), 1e-9);
}

TEST(LabCli, DischargeEmptiesTheFunnelAndConservesMass) {
  test::TempDir dir;
  test::write_text(dir / "d.yaml", kBeads2mm +
                                       "discharge:\n"
                                       "  funnel: {top_diameter: 0.035, outlet_diameter: 0.012, stem_length: 0.004, outlet_height: 0.02, material: perspex}\n"
                                       "  fill: [{shape: bead, material: glass, count: 120}]\n"
                                       "  settle: {speed: 0.01, time: 0.03}\n"
                                       "  fill_time: 0.6\n"
                                       "  max_time: 2\n");
  std::string err;
  ASSERT_EQ(test::run_cli("discharge " + (dir / "d.yaml").string() + " --no-progress -o " + (dir / "out").string(), &err), 0) << err;
  const auto r = read_json(dir / "out" / "discharge.json");
  const double bead = 2500 * 4.0 / 3.0 * M_PI * 1e-9;
  EXPECT_NEAR(r["fill_mass"].get<double>(), 120 * bead, 1e-12);
  EXPECT_NEAR(r["discharged_mass"].get<double>(), 120 * bead, 1e-12);  // every bead leaves through the outlet
  EXPECT_TRUE(r["emptied"].get<bool>());
  EXPECT_GT(r["mass_flow_rate"].get<double>(), 0.0);
  EXPECT_GT(r["discharge_time"].get<double>(), 0.0);
}

TEST(LabCli, GentleVibrationMovesTheBedWithTheBox) {
  // Γ = A(2πf)²/g = 0.1 < 1: a bed resting on the floor follows the box rigidly, so at a
  // quarter period its mean height has risen by the amplitude A and at half a period it is back.
  test::TempDir dir;
  std::string csv = "id,shape,material,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,mass\n";
  int id = 0;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 3; ++j)
      csv += fmt::format("{},bead,glass,{},{},0.001,1,0,0,0,0,0,0,0,0,0,0\n", id++, 0.0015 + 0.0021 * i, 0.0012 + 0.0021 * j);
  test::write_text(dir / "bed.csv", csv);
  const double A = 0.001, f = 5.0;
  test::write_text(dir / "v.yaml", kBeads2mm + fmt::format("vibrate:\n  from: bed.csv\n"
                                                           "  box: {{width: 0.024, depth: 0.0075, height: 0.02, material: perspex}}\n"
                                                           "  amplitude: {}\n  frequency: {}\n  duration: 0.1\n"
                                                           "  snapshots: [0.05, 0.1]\n", A, f));
  std::string err;
  ASSERT_EQ(test::run_cli("vibrate " + (dir / "v.yaml").string() + " --no-progress -o " + (dir / "out").string(), &err), 0) << err;
  const auto r = read_json(dir / "out" / "vibrate.json");
  ASSERT_EQ(r["snapshots"].size(), 2u);
  auto mean_z = [&](const std::string& file) {
    const CsvTable t = CsvTable::read(dir / "out" / file);
    double z = 0;
    for (std::size_t i = 0; i < t.rows(); ++i) z += t.number(i, t.column("z"));
    return z / t.rows();
  };
  const double z0 = 0.001;  // resting height (overlap under gravity is ~1 µm)
  EXPECT_NEAR(mean_z(r["snapshots"][0]["particles"].get<std::string>()) - z0, A, 0.05 * A);  // t = T/4
  EXPECT_NEAR(mean_z(r["snapshots"][1]["particles"].get<std::string>()) - z0, 0.0, 0.05 * A);  // t = T/2
  EXPECT_EQ(r["run"]["lost"].get<long>(), 0);
}

TEST(LabCli, VibrateSegregationFollowsTheBoxAtEverySnapshot) {
  // The gentle vibration's bed, glass on the left and blue on the right of x = 12 mm: it
  // rides with the box, so every analysis — t = 0 and each snapshot, in the box where the
  // vibration has it — sees the same state: pure halves (CoV 1) and the same front view.
  test::TempDir dir;
  std::string csv = "id,shape,material,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,mass\n";
  int id = 0;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 3; ++j) {
      const double x = 0.0012 + 0.0021 * i;
      csv += fmt::format("{},bead,{},{},{},0.001,1,0,0,0,0,0,0,0,0,0,0\n", id++, x > 0.012 ? "blue" : "glass", x, 0.0012 + 0.0021 * j);
    }
  test::write_text(dir / "bed.csv", csv);
  test::write_text(dir / "v.yaml",
                   test::kBinaryBeads2mm +
                   "vibrate:\n  from: bed.csv\n"
                   "  box: {width: 0.024, depth: 0.0075, height: 0.02, material: perspex}\n"
                   "  amplitude: 0.001\n  frequency: 5\n  duration: 0.1\n  snapshots: [0.05, 0.1]\n"
                   "  segregation:\n"
                   "    front_view: {px_per_mm: 10, grid: 1x2, min_fill: 0.2}\n"
                   "    layers: {thickness_mm: 2.5, bins_x: 2, bins_z: 1}\n"
                   "    whole: {bins: [2, 1, 1]}\n"
                   "    min_particles: 2\n");
  std::string err;
  ASSERT_EQ(test::run_cli("vibrate " + (dir / "v.yaml").string() + " --no-progress -o " + (dir / "out").string(), &err), 0) << err;
  const auto r = read_json(dir / "out" / "vibrate.json");
  const auto& seg = r["segregation"];
  ASSERT_EQ(seg["time"].size(), 3u);
  EXPECT_EQ(seg["time"][0].get<double>(), 0.0);
  EXPECT_NEAR(seg["time"][2].get<double>(), 0.1, 1e-5);  // the step nearest the snapshot time
  const double front0 = seg["states"][0]["front_view"]["materials"]["blue"]["cov"].get<double>();
  for (const auto& s : seg["states"]) {
    EXPECT_NEAR(s["whole"]["materials"]["blue"]["number"]["cov"].get<double>(), 1.0, 1e-12);
    ASSERT_EQ(s["layers"].size(), 3u);
    for (const auto& layer : s["layers"]) EXPECT_NEAR(layer["materials"]["blue"]["number"]["cov"].get<double>(), 1.0, 1e-12);
    EXPECT_NEAR(s["front_view"]["materials"]["blue"]["cov"].get<double>(), front0, 1e-3);
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "out/segregation/cov_vs_time.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out/segregation/t0.050/front_id.png"));
}

TEST(LabCli, ReplicatesReportMeanAndStd) {
  test::TempDir dir;
  test::write_text(dir / "drop.yaml", kBeads2mm + "drop: {shape: bead, material: glass, plate_material: perspex, height: 0.01}\n");
  std::string err;
  ASSERT_EQ(test::run_cli("drop " + (dir / "drop.yaml").string() + " --no-progress --replicates 2 -o " + (dir / "out").string(),
                          &err), 0) << err;
  const auto r = read_json(dir / "out" / "drop_replicates.json");
  EXPECT_EQ(r["replicates"].get<int>(), 2);
  EXPECT_NEAR(r["mean"]["restitution"].get<double>(), 0.5, 0.03);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "rep_1" / "drop.json"));
}

TEST(LabCli, ConfigErrorsNameTheKey) {
  test::TempDir dir;
  const auto cfg = (dir / "bad.yaml").string();
  std::string err;
  test::write_text(cfg, kBeads2mm + "heap:\n  box: {width: 0.05, material: perspex}\n  funnel: {outlet: 0.01}\n  feed: []\n");
  EXPECT_EQ(test::run_cli("heap " + cfg, &err), 1);
  EXPECT_NE(err.find("heap.funnel.outlet: unknown key"), std::string::npos) << err;
  test::write_text(cfg, kBeads2mm + "heap:\n  box: {material: steel}\n  feed: [{shape: bead, material: glass, count: 1}]\n");
  EXPECT_EQ(test::run_cli("heap " + cfg, &err), 1);
  EXPECT_NE(err.find("heap.box.material: unknown material 'steel'"), std::string::npos) << err;
  test::write_text(cfg, kBeads2mm + "heap:\n  box: {material: perspex}\n  funnel: {top_diameter: 0.01, outlet_diameter: 0.02}\n"
                                    "  feed: [{shape: bead, material: glass, count: 1}]\n");
  EXPECT_EQ(test::run_cli("heap " + cfg, &err), 1);
  EXPECT_NE(err.find("outlet_diameter: must be smaller than top_diameter"), std::string::npos) << err;
  // A stem wider than the box reaching into it: grains would rest on the walls' top edges.
  test::write_text(cfg, kBeads2mm + "heap:\n  box: {width: 0.06, depth: 0.008, height: 0.05, material: perspex}\n"
                                    "  funnel: {top_diameter: 0.03, outlet_diameter: 0.009, stem_length: 0.005, outlet_height: 0.045}\n"
                                    "  feed: [{shape: bead, material: glass, count: 1}]\n");
  EXPECT_EQ(test::run_cli("heap " + cfg, &err), 1);
  EXPECT_NE(err.find("heap.funnel.outlet_diameter: 9 mm is wider than the box depth 8 mm"), std::string::npos) << err;
  test::write_text(cfg, kBeads2mm + "heap:\n  box: {material: perspex}\n  funnel: false\n"
                                    "  feed: [{shape: bead, material: glass, count: 1}]\n");
  EXPECT_EQ(test::run_cli("heap " + cfg, &err), 1);
  EXPECT_NE(err.find("heap.feed_region: is required with funnel: false"), std::string::npos) << err;
  test::write_text(cfg, kBeads2mm + "drop: {shape: bead, material: glass, plate_material: perspex, height: .nan}\n");
  EXPECT_EQ(test::run_cli("drop " + cfg, &err), 1);
  EXPECT_NE(err.find("drop.height"), std::string::npos) << err;
}

TEST(StudyData, TablesLoadWithEveryPairDefined) {
  test::TempDir dir;
  struct Case {
    const char* file;
    const char* a;
    const char* b;
    double friction, restitution, surface_energy;
  };
  // Spot values: Table 4.1 (TAED–TAED CoF 0.76, CoR 0.32), Table 5.1 / §5.5 (EP–EP 0.75,
  // 0.10, 0.25 J/m²; EP–TAED 0.060 J/m²), Table 6.3 (agglomerate–perspex 0.42, 0.28).
  const Case cases[] = {{"binary_bp_taed_clumps.yaml", "TAED", "TAED", 0.76, 0.32, 0},
                        {"binary_bp_taed_spheres.yaml", "BP", "perspex", 0.42, 0.28, 0},
                        {"ternary_bp_taed_ep.yaml", "EP", "EP", 0.75, 0.10, 0.25},
                        {"ternary_bp_taed_ep.yaml", "TAED", "EP", 0.75, 0.20, 0.060},
                        {"agglomerated_ep_case1.yaml", "BP", "EP", 0.70, 0.20, 0},
                        {"agglomerated_ep_case2.yaml", "agglomerate", "perspex", 0.42, 0.28, 0}};
  for (const auto& c : cases) {
    const auto cfg = dir / "cfg.yaml";
    test::write_text(cfg, std::string("include: ") + PB_SOURCE_DIR + "/data/study/" + c.file + "\nheap: {}\n");
    const Scenario s = read_scenario(load_scenario_node(cfg), "heap");
    const int a = s.materials.index(c.a, "test"), b = s.materials.index(c.b, "test");
    for (std::size_t i = 0; i < s.materials.size(); ++i)
      for (std::size_t j = 0; j < s.materials.size(); ++j) {
        const bool wall_wall = s.materials.material(int(i)).name == "perspex" && s.materials.material(int(j)).name == "perspex";
        if (!wall_wall) {
          EXPECT_TRUE(s.materials.has_pair(int(i), int(j))) << c.file << " " << i << "/" << j;
        }
      }
    const auto& law = s.materials.law(a, b);
    EXPECT_DOUBLE_EQ(law.mu, c.friction) << c.file;
    EXPECT_NEAR(law.beta, std::log(c.restitution) / std::sqrt(std::log(c.restitution) * std::log(c.restitution) + M_PI * M_PI), 1e-12);
    EXPECT_DOUBLE_EQ(law.gamma, c.surface_energy) << c.file;
  }
}

TEST(StudyData, HeapGeometryIsTheStudysBox) {
  // data/geometry: the 191 × 16 × 200 mm box (thesis §4.1) and the funnel above its centre, in mm.
  const Scenario s = load_scenario(std::string(PB_SOURCE_DIR) + "/data/geometry/heap_scenario.yaml");
  ASSERT_EQ(s.walls.size(), 2u);
  Eigen::Vector3d lo, hi;
  mesh_bounds(s.walls[0].mesh, lo, hi);
  EXPECT_TRUE(lo.isZero(1e-9));
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3d(0.191, 0.016, 0.2), 1e-9));
  mesh_bounds(s.walls[1].mesh, lo, hi);
  EXPECT_NEAR(0.5 * (lo.x() + hi.x()), 0.0955, 1e-6);  // funnel axis over the box centre
  EXPECT_NEAR(0.5 * (lo.y() + hi.y()), 0.008, 1e-6);
  EXPECT_NEAR(lo.z(), 0.2, 1e-6);                       // outlet at the box's top edge
  EXPECT_NEAR(hi.x() - lo.x(), 0.075, 1e-4);            // 75 mm mouth
  for (const auto& f : s.factories) {                   // feed region inside the funnel
    EXPECT_GT(f.region_min.z(), lo.z());
    EXPECT_LT(f.region_max.z(), hi.z());
  }
}

TEST(ScenarioInclude, ClumpFromAShapeSweepRow) {
  test::TempDir dir;
  test::write_text(dir / "sweep.json",
                   R"({"spheres": [[0,0,0,0.001]], "sweep": [{"n_spheres": 1, "spheres": [[0,0,0,0.001]]},
                       {"n_spheres": 2, "spheres": [[-0.0005,0,0,0.0008],[0.0005,0,0,0.0008]]}]})");
  test::write_text(dir / "base.yaml", kBeads2mm);
  test::write_text(dir / "s.yaml", "include: base.yaml\nduration: 0.1\ntime_step: 1e-6\n"
                                   "shapes: {duo: {clump: 'sweep.json#2'}}\n");
  const Scenario s = load_scenario(dir / "s.yaml");
  ASSERT_EQ(s.shapes.size(), 2u);
  EXPECT_EQ(s.shapes[1].spheres.size(), 2u);
  EXPECT_DOUBLE_EQ(s.shapes[1].max_radius(), 0.0008);
  test::write_text(dir / "bad.yaml", "include: base.yaml\nduration: 0.1\ntime_step: 1e-6\nshapes: {x: {clump: 'sweep.json#7'}}\n");
  try {
    load_scenario(dir / "bad.yaml");
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has no 7-sphere row"), std::string::npos) << e.what();
  }
}

TEST(ScenarioInclude, LocalDefinitionsWinOverIncluded) {
  test::TempDir dir;
  test::write_text(dir / "base.yaml", kBeads2mm);
  test::write_text(dir / "s.yaml", "include: base.yaml\nduration: 0.1\ntime_step: 1e-6\n"
                                   "materials: {glass: {density: 2000, shear_modulus: 1.0e7, poisson: 0.25}}\n"
                                   "interactions: [{pair: [glass, glass], restitution: 0.9, friction: 0.1}]\n");
  const Scenario s = load_scenario(dir / "s.yaml");
  EXPECT_DOUBLE_EQ(s.materials.material(s.materials.index("glass", "t")).density, 2000);
  EXPECT_DOUBLE_EQ(s.materials.material(s.materials.index("perspex", "t")).density, 1190);
  const int g = s.materials.index("glass", "t");
  EXPECT_DOUBLE_EQ(s.materials.law(g, g).mu, 0.1);
  EXPECT_EQ(s.shapes.size(), 1u);
  test::write_text(dir / "loop.yaml", "include: loop.yaml\n");
  EXPECT_THROW(load_scenario(dir / "loop.yaml"), Error);
}

}  // namespace
}  // namespace pb::dem
