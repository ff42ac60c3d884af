// The lab tests called in-process through the typed API: results that hold physically, no
// files without an output folder, and the same numbers as the CLI.
#include <gtest/gtest.h>

#include <numbers>
#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "pb/core/csv.hpp"
#include "pb/dem/scenario_reader.hpp"
#include "pb/lab/drop.hpp"
#include "pb/lab/heap.hpp"
#include "pb/lab/lab_config.hpp"
#include "pb/lab/lab_tests.hpp"
#include "pb/lab/pack.hpp"
#include "support/bead_configs.hpp"
#include "support/temp_dir.hpp"

namespace pb::lab {
namespace {

const std::string& kBeads = test::kBeads2mm;

const std::string kTinyHeap =
    "seed: 5\n"
    "heap:\n"
    "  box: {width: 0.05, depth: 0.016, height: 0.04, material: perspex}\n"
    "  funnel: {top_diameter: 0.035, outlet_diameter: 0.013, stem_length: 0.004, outlet_height: 0.03}\n"
    "  feed: [{shape: bead, material: glass, mass_rate: 0.03, total_mass: 0.0012}]\n"
    "  settle: {speed: 0.01, time: 0.05}\n"
    "  max_time: 3\n";

/// Every file under `dir`, recursively.
std::vector<std::string> files_under(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) out.push_back(e.path().string());
  return out;
}

/// Runs `f` with the working directory in `dir`.
template <class F>
void in_dir(const std::filesystem::path& dir, F&& f) {
  const auto old = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  try {
    f();
  } catch (...) {
    std::filesystem::current_path(old);
    throw;
  }
  std::filesystem::current_path(old);
}

TEST(LabApi, HeapWithoutOutputFolderWritesNoFile) {
  test::TempDir cfg_dir;
  const auto work = cfg_dir / "work";
  std::filesystem::create_directories(work);
  test::write_text(cfg_dir / "heap.yaml", kBeads + kTinyHeap);
  const LabConfig c = load_lab_config(cfg_dir / "heap.yaml", "heap");
  const auto before = files_under(cfg_dir.path());
  HeapResult r;
  in_dir(work, [&] {
    RunControl rc;  // no out_dir
    rc.threads = 1;
    r = run_heap(c.scenario, read_heap_setup(c.section, c.scenario), rc);
  });
  EXPECT_TRUE(files_under(work).empty());
  EXPECT_EQ(files_under(cfg_dir.path()), before);
  // The typed result holds together: mass by material sums to the heap mass, density is
  // mass over profile volume, the funnel emptied after the first particle left it.
  const double bead = 2500 * 4.0 / 3.0 * M_PI * 1e-9;
  EXPECT_EQ(r.run.inserted, static_cast<long>(std::floor(0.0012 / bead + 1e-9)));
  ASSERT_EQ(r.mass_by_material.size(), 1u);
  EXPECT_NEAR(r.mass_by_material.at("glass"), r.heap_mass, 1e-15);
  EXPECT_NEAR(r.heap_mass, r.run.inserted * bead, 1e-12);
  EXPECT_NEAR(r.bulk_density, r.heap_mass / (r.angle.area * 0.016), 1e-9 * r.bulk_density);
  // The profile bounds the heap from above, so the density is at most a close packing's;
  // a heap this small (a few layers) has much empty profile area at its foot.
  EXPECT_LT(r.bulk_density, 0.75 * 2500);
  EXPECT_GT(r.bulk_density, 0.15 * 2500);
  ASSERT_TRUE(r.first_out && r.funnel_empty && r.discharge_time);
  EXPECT_GT(*r.funnel_empty, *r.first_out);
  EXPECT_GT(r.angle.height, 0.002);
  EXPECT_TRUE(r.settled);
  for (const auto& [name, f] : r.outlet.fraction)
    for (double x : f) EXPECT_NEAR(x, 1.0, 1e-12) << name;  // one material: every bin all glass
}

TEST(LabApi, HeapThroughTheCliGivesTheSameNumbers) {
  test::TempDir dir;
  // With a ParaView series on the CLI's side: writing it must not change a number.
  test::write_text(dir / "heap.yaml", kBeads + kTinyHeap + "output: {every: 0.1}\n");
  std::string err;
  ASSERT_EQ(test::run_cli("heap " + (dir / "heap.yaml").string() + " --threads 1 --no-progress -o " + (dir / "out").string(), &err), 0)
      << err;
  for (const char* f : {"heap.png", "outlet.png", "walls_final.vtp", "series/spheres.pvd", "series/walls.vtp",
                        "series/spheres_000003.vtp"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  const auto cli = nlohmann::json::parse(test::read_text(dir / "out" / "heap.json"));
  const LabConfig c = load_lab_config(dir / "heap.yaml", "heap");
  RunControl rc;
  rc.threads = 1;
  const nlohmann::json api = run_lab(c, {}, rc);
  for (const char* k : {"angle_of_repose_deg", "angle_of_repose_fit_deg", "heap_mass", "bulk_density", "heap_height"})
    EXPECT_EQ(cli[k].get<double>(), api[k].get<double>()) << k;
  EXPECT_EQ(cli["discharge"], api["discharge"]);
  EXPECT_EQ(cli["run"]["steps"], api["run"]["steps"]);
}

/// Runs the heap config `text` on one thread with its files in dir/out.
HeapResult run_heap_in(const test::TempDir& dir, const std::string& text) {
  test::write_text(dir / "heap.yaml", text);
  const LabConfig c = load_lab_config(dir / "heap.yaml", "heap");
  RunControl rc;
  rc.threads = 1;
  rc.out_dir = dir / "out";
  std::filesystem::create_directories(*rc.out_dir);
  return run_heap(c.scenario, read_heap_setup(c.section, c.scenario), rc);
}

TEST(LabApi, HeapSegregationSectionAnalysesTheFinalState) {
  // Two materials of identical 2 mm beads, half the mass each.
  test::TempDir dir;
  const HeapResult r = run_heap_in(dir, test::kBinaryBeads2mm + test::kBinaryBeadHeap);
  ASSERT_FALSE(r.segregation.is_null());
  const auto& s = r.segregation;
  // Every used front-view bin's concentrations add up to 1, so the means do.
  ASSERT_GE(s["front_view"]["bins_used"].get<int>(), 1);
  EXPECT_NEAR(s["front_view"]["materials"]["glass"]["mean"].get<double>() +
                  s["front_view"]["materials"]["blue"]["mean"].get<double>(),
              1.0, 1e-9);
  // The whole heap's number fraction is that of its bins in use, and those hold the heap's
  // beads but the few in bins dropped for holding fewer than min_particles (2) beads.
  const auto whole = nlohmann::json::parse(test::read_text(dir / "out/segregation/whole.json"));
  EXPECT_EQ(whole["particles_outside_region"].get<long>(), 0);
  double glass = 0, beads = 0;
  for (const auto& bin : whole["bin_counts"]) glass += bin["number"]["glass"].get<double>(), beads += bin["particles"].get<double>();
  EXPECT_NEAR(whole["materials"]["glass"]["number"]["P"].get<double>(), glass / beads, 1e-12);
  const double heap_beads = r.heap_mass / (2500 * 4.0 / 3.0 * std::numbers::pi * 1e-9);
  EXPECT_LE(beads, heap_beads + 1e-6);
  EXPECT_GE(beads, heap_beads - whole["bins_dropped"].get<double>() - 1e-6);
  ASSERT_EQ(s["layers"].size(), 2u);
  EXPECT_NEAR(s["layer_thickness"].get<double>(), 0.008, 1e-12);
  for (const char* f : {"segregation.json", "front_id.png", "front.json", "front_map_blue.png", "layers.png", "whole.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out/segregation" / f)) << f;
  EXPECT_TRUE(to_json(r).contains("segregation"));
}

TEST(LabApi, AnUnanalysableSegregationPartKeepsTheHeap) {
  // A 50 mm bin is taller than this heap: the analysis says so, the heap's results stand.
  std::string heap = test::kBinaryBeadHeap;
  heap.replace(heap.find("bin_mm: 2.5"), 11, "bin_mm: 50");
  test::TempDir dir;
  const HeapResult r = run_heap_in(dir, test::kBinaryBeads2mm + heap);
  ASSERT_TRUE(r.segregation.contains("error"));
  EXPECT_NE(r.segregation["error"].get<std::string>().find("segregation front_view"), std::string::npos);
  EXPECT_GT(r.heap_mass, 0.0);
  EXPECT_TRUE(std::filesystem::exists(dir / "out/particles_final.csv"));
}

TEST(LabApi, ParametersReachTheRun) {
  // A drop with the restitution of the glass–perspex pair overridden: the measured
  // restitution follows the override, and the report lists it.
  test::TempDir dir;
  test::write_text(dir / "drop.yaml", kBeads + "time_step: {rayleigh_fraction: 0.05}\n"
                                               "drop: {shape: bead, material: glass, plate_material: perspex, height: 0.02}\n");
  const LabConfig c = load_lab_config(dir / "drop.yaml", "drop");
  for (double e : {0.3, 0.8}) {
    ParameterSet p;
    p.set("interactions[glass,perspex].restitution", e);
    const nlohmann::json r = run_lab(c, p);
    EXPECT_NEAR(r["restitution"].get<double>(), e, 0.02 * e);
    EXPECT_EQ(r["parameters"]["interactions[glass,perspex].restitution"].get<double>(), e);
  }
  // The typed call: a larger drop height gives the free-fall impact speed.
  DropSetup d = read_drop_setup(c.section, c.scenario);
  d.height = 0.05;
  const DropResult r = run_drop(c.scenario, d);
  EXPECT_NEAR(r.impact_velocity, std::sqrt(2 * 9.81 * 0.05), 0.002);
  EXPECT_NEAR(r.restitution, 0.5, 0.01);
}

TEST(LabApi, PackTypedResult) {
  test::TempDir dir;
  test::write_text(dir / "pack.yaml", kBeads +
                                          "pack:\n"
                                          "  cylinder: {diameter: 0.02, height: 0.03, material: perspex}\n"
                                          "  feed: [{shape: bead, material: glass, count: 400}]\n"
                                          "  pour_height: 0.02\n"
                                          "  settle: {speed: 0.02, time: 0.03}\n"
                                          "  core_margin: 0.003\n"
                                          "  max_time: 1.5\n");
  const LabConfig c = load_lab_config(dir / "pack.yaml", "pack");
  RunControl rc;
  rc.threads = 1;
  const PackResult r = run_pack(c.scenario, read_pack_setup(c.section, c.scenario), rc);
  EXPECT_EQ(r.run.inserted, 400);
  EXPECT_NEAR(r.mass, 400 * 2500 * 4.0 / 3.0 * M_PI * 1e-9, 1e-9);
  EXPECT_GT(r.core.solid_fraction, 0.5);  // a poured random packing of equal spheres
  EXPECT_LT(r.core.solid_fraction, 0.66);
  EXPECT_NEAR(r.core.bulk_density, 2500 * r.core.solid_fraction, 1e-6 * r.core.bulk_density);
}

TEST(LabApi, CancelStopsARun) {
  test::TempDir dir;
  test::write_text(dir / "heap.yaml", kBeads + kTinyHeap);
  const LabConfig c = load_lab_config(dir / "heap.yaml", "heap");
  std::atomic<bool> cancel{true};
  RunControl rc;
  rc.cancel = &cancel;
  EXPECT_THROW(run_heap(c.scenario, read_heap_setup(c.section, c.scenario), rc), Cancelled);
}

TEST(LabApi, SweepGridOverTwoPathsBeforeAnyRun) {
  test::TempDir dir;
  test::write_text(dir / "drop.yaml", kBeads + "time_step: {rayleigh_fraction: 0.05}\n"
                                               "drop: {shape: bead, material: glass, plate_material: perspex, height: 0.01}\n");
  std::string err;
  ASSERT_EQ(test::run_cli("drop " + (dir / "drop.yaml").string() +
                              " --no-progress --sweep 'interactions[glass,*].restitution=0.4,0.7' --sweep 'materials.glass.density=2000,3000,4000'"
                              " -o " + (dir / "out").string(), &err), 0) << err;
  const auto sw = nlohmann::json::parse(test::read_text(dir / "out" / "drop_sweep.json"));
  ASSERT_EQ(sw["runs"].size(), 6u);  // 2 × 3 points
  std::set<std::pair<double, double>> seen;
  for (const auto& row : sw["runs"]) {
    const double e = row["parameters"]["interactions[glass,*].restitution"].get<double>();
    const double rho = row["parameters"]["materials.glass.density"].get<double>();
    seen.insert({e, rho});
    EXPECT_EQ(row["result"]["parameters"], row["parameters"]);  // each run carries its parameters
    EXPECT_NEAR(row["result"]["restitution"].get<double>(), e, 0.02 * e);
  }
  EXPECT_EQ(seen.size(), 6u);
  // The CSV: every row as wide as the header, each value under its own column (the drop test
  // has a restitution and no angle: the angle columns stay empty, not shifted away).
  const CsvTable csv = CsvTable::read(dir / "out" / "drop_sweep.csv");
  ASSERT_EQ(csv.rows(), 6u);
  const int ce = csv.column("interactions[glass;*].restitution"), cr = csv.column("restitution", "1");
  EXPECT_EQ(csv.text(0, csv.column("angle_of_repose_deg", "deg")), "");
  for (std::size_t i = 0; i < csv.rows(); ++i) EXPECT_NEAR(csv.number(i, cr), csv.number(i, ce), 0.02 * csv.number(i, ce));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "drop_sweep_restitution.png"));
  // A bad path or an impossible value anywhere in the grid: one line naming it, no run.
  for (const std::string bad : {"'interactions[glass,*].restitution=0.4,1.5'", "'materials.glas.density=1,2'",
                                "'material.glass.density=1'", "'interactions[glass,steal].friction=0.1'"}) {
    EXPECT_EQ(test::run_cli("drop " + (dir / "drop.yaml").string() + " --no-progress --sweep 'shapes.bead.scale=1,2' --sweep " +
                                bad + " -o " + (dir / "bad").string(), &err), 1) << bad;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad" / "sweep_0")) << bad;
  }
  EXPECT_NE(err.find("interactions[glass,steal].friction"), std::string::npos) << err;
}

}  // namespace
}  // namespace pb::lab
