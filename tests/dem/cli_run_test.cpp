// `powderbench dem run` end to end: outputs, resume equals the uninterrupted run, errors.
#include <gtest/gtest.h>
#include <vtkNew.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkStringArray.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "support/temp_dir.hpp"

namespace {
using pb::test::read_text;
using pb::test::run_cli;
using pb::test::write_text;

std::string scenario(double duration) {
  return R"(seed: 5
time_step: {rayleigh_fraction: 0.2}
duration: )" + std::to_string(duration) + R"(
materials:
  g: {density: 1000, shear_modulus: 1.0e7, poisson: 0.25}
interactions:
  - {pair: [g, g], restitution: 0.4, friction: 0.5, rolling_friction: 0.02}
shapes:
  bead: {sphere: 0.5e-3}
  duo: {spheres: [[-0.3e-3, 0, 0, 0.45e-3], [0.3e-3, 0, 0, 0.45e-3]]}
factories:
  - {shape: bead, material: g, count: 40, region: {box: {min: [-0.004, -0.004, 0.004], max: [0.004, 0.004, 0.012]}}}
  - {shape: duo, material: g, count: 20, region: {box: {min: [-0.004, -0.004, 0.004], max: [0.004, 0.004, 0.012]}}}
walls:
  - {box: {min: [-0.005, -0.005, 0], max: [0.005, 0.005, 0.02]}, material: g}
output: {every: 0.01, vtk: true, csv: true, checkpoint_every: 0.01}
)";
}

TEST(DemCli, RunWritesEveryOutput) {
  pb::test::TempDir dir;
  write_text(dir / "s.yaml", scenario(0.02));
  std::string err;
  ASSERT_EQ(run_cli("dem run " + (dir / "s.yaml").string() + " -o " + (dir / "out").string(), &err), 0) << err;
  for (const char* f : {"particles_final.csv", "spheres_final.csv", "spheres_final.vtp", "spheres.pvd", "checkpoint.bin",
                        "summary.json", "scenario.yaml", "particles_000002.csv", "spheres_000001.vtp"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  const auto summary = nlohmann::json::parse(read_text(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["particles"], 60);
  EXPECT_EQ(summary["spheres"], 80);
  EXPECT_GT(double(summary["sphere_steps_per_s"]), 0.0);
  EXPECT_EQ(summary["units"]["sphere_steps_per_s"], "1/s");
  EXPECT_EQ(summary["units"]["kinetic_energy"], "J");
  for (const char* f : {"walls.vtp"}) EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "walls.pvd"));  // the box does not move
  const std::string csv = read_text(dir / "out" / "particles_final.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "id,shape,material,x [m],y [m],z [m],qw,qx,qy,qz,vx [m/s],vy [m/s],vz [m/s],wx [rad/s],wy [rad/s],wz [rad/s],"
            "mass [kg],scale");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 61);
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((dir / "out" / "spheres_final.vtp").c_str());
  reader->Update();
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 80);
  EXPECT_NE(reader->GetOutput()->GetPointData()->GetArray("radius"), nullptr);
  auto* diameter = reader->GetOutput()->GetPointData()->GetArray("diameter");
  ASSERT_NE(diameter, nullptr);
  EXPECT_DOUBLE_EQ(diameter->GetTuple1(0), 2 * reader->GetOutput()->GetPointData()->GetArray("radius")->GetTuple1(0));
  auto* names = vtkStringArray::SafeDownCast(reader->GetOutput()->GetFieldData()->GetAbstractArray("material_names"));
  ASSERT_NE(names, nullptr);
  ASSERT_EQ(names->GetNumberOfValues(), 1);
  EXPECT_EQ(names->GetValue(0), "g");
  const std::string pvd = read_text(dir / "out" / "spheres.pvd");
  int datasets = 0;
  for (std::size_t p = pvd.find("<DataSet"); p != std::string::npos; p = pvd.find("<DataSet", p + 1)) ++datasets;
  EXPECT_EQ(datasets, 3);  // t = 0, 0.01, 0.02
}

TEST(DemCli, ResumedRunEqualsTheUninterruptedOne) {
  pb::test::TempDir dir;
  write_text(dir / "whole.yaml", scenario(0.03));
  ASSERT_EQ(run_cli("dem run " + (dir / "whole.yaml").string() + " -o " + (dir / "whole").string()), 0);
  write_text(dir / "split.yaml", scenario(0.015));
  ASSERT_EQ(run_cli("dem run " + (dir / "split.yaml").string() + " -o " + (dir / "split").string()), 0);
  write_text(dir / "split.yaml", scenario(0.03));  // extend the run, then continue it
  std::string err;
  ASSERT_EQ(run_cli("dem run --resume " + (dir / "split").string(), &err), 0) << err;
  EXPECT_EQ(read_text(dir / "whole" / "particles_final.csv"), read_text(dir / "split" / "particles_final.csv"));
  EXPECT_EQ(read_text(dir / "whole" / "particles_000003.csv"), read_text(dir / "split" / "particles_000003.csv"));
}

/// DataSet file names of a .pvd.
std::vector<std::string> pvd_files(const std::string& pvd) {
  std::vector<std::string> out;
  static const std::regex re("file=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), re); it != std::sregex_iterator(); ++it) out.push_back((*it)[1]);
  return out;
}

// The split run ends on a snapshot's step a little before its grid time (t = n dt with
// 0.02 / dt = 6451.3: n = 6451), so the snapshot and then the checkpoint are written at that
// step; the resume must neither write that snapshot again one step late nor list it twice.
TEST(DemCli, AResumeListsEachFrameOnceAndClearsOrphanedTemporaries) {
  pb::test::TempDir dir;
  auto text = [](double duration) {
    return std::regex_replace(scenario(duration), std::regex(R"(time_step: \{rayleigh_fraction: 0.2\})"),
                              "time_step: 3.1001503572923286e-06");  // 0.02 / 6451.3
  };
  write_text(dir / "whole.yaml", text(0.03));
  ASSERT_EQ(run_cli("dem run " + (dir / "whole.yaml").string() + " -o " + (dir / "whole").string()), 0);
  write_text(dir / "split.yaml", text(0.02));
  ASSERT_EQ(run_cli("dem run " + (dir / "split.yaml").string() + " -o " + (dir / "split").string()), 0);
  // A write killed before its rename, by a process that is gone.
  const auto orphan = dir / "split" / ".checkpoint.tmp999999999-0.bin";
  write_text(orphan, "half a checkpoint");
  write_text(dir / "split.yaml", text(0.03));
  std::string err;
  ASSERT_EQ(run_cli("dem run --resume " + (dir / "split").string(), &err), 0) << err;
  EXPECT_FALSE(std::filesystem::exists(orphan));
  const auto files = pvd_files(read_text(dir / "split" / "spheres.pvd"));
  EXPECT_EQ(files, pvd_files(read_text(dir / "whole" / "spheres.pvd")));
  EXPECT_EQ(files.size(), 4u);  // t = 0, 0.01, 0.02, 0.03, each once
  for (const char* f : {"particles_000002.csv", "particles_000003.csv", "particles_final.csv"})
    EXPECT_EQ(read_text(dir / "whole" / f), read_text(dir / "split" / f)) << f;
  // Resuming a finished run says so and changes nothing.
  const std::string before = read_text(dir / "split" / "particles_final.csv");
  ASSERT_EQ(run_cli("dem run --resume " + (dir / "split").string(), &err), 0) << err;
  EXPECT_NE(err.find("already complete"), std::string::npos) << err;
  EXPECT_EQ(read_text(dir / "split" / "particles_final.csv"), before);
}

TEST(DemCli, AFactoryWhoseRegionIsFullSaysSo) {
  pb::test::TempDir dir;
  std::string text = scenario(0.01);
  const std::string from = "count: 40, region: {box: {min: [-0.004, -0.004, 0.004], max: [0.004, 0.004, 0.012]}}";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "count: 5000, region: {box: {min: [-0.004, -0.004, 0.004], max: [0.004, 0.004, 0.006]}}");
  write_text(dir / "full.yaml", text);
  std::string err;
  ASSERT_EQ(run_cli("dem run " + (dir / "full.yaml").string() + " --no-progress -o " + (dir / "out").string(), &err), 0) << err;
  EXPECT_NE(err.find("factories[0] inserted"), std::string::npos) << err;
  EXPECT_NE(err.find("of 5000 bodies"), std::string::npos) << err;
  EXPECT_EQ(err.find("factories[1]"), std::string::npos) << err;  // the other one placed all 20
}

TEST(DemCli, BadScenarioFailsWithOneLineAndWritesNothing) {
  pb::test::TempDir dir;
  write_text(dir / "bad.yaml", scenario(0.01) + "colour: blue\n");
  std::string err;
  EXPECT_NE(run_cli("dem run " + (dir / "bad.yaml").string() + " -o " + (dir / "out").string(), &err), 0);
  EXPECT_NE(err.find("bad.yaml: colour: unknown key"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  EXPECT_NE(run_cli("dem run --resume " + (dir / "nowhere").string(), &err), 0);
  EXPECT_NE(err.find("run.json"), std::string::npos) << err;
}

}  // namespace
