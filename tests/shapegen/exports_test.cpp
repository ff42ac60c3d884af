// Each export format parses back to the same spheres.
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pb/core/error.hpp"
#include "pb/shapegen/clump_io.hpp"
#include "pb/shapegen/code_exports.hpp"
#include "pb/shapegen/mesh_io.hpp"
#include "pb/shapegen/synthetic_grains.hpp"
#include "support/liggghts.hpp"
#include "support/temp_dir.hpp"

namespace {
using namespace pb::shapegen;

std::vector<Sphere> some_spheres() {
  return {{Eigen::Vector3d(1e-4, -2e-4, 3e-5), 4e-4}, {Eigen::Vector3d(-3e-4, 1e-4, 0), 2.5e-4},
          {Eigen::Vector3d(0, 0, -1.23456789e-4), 3.3e-4}};
}

/// Rows of numbers from a text table: `skip_header` lines dropped, '#' lines ignored.
std::vector<std::vector<double>> read_table(const std::filesystem::path& p, char sep, int skip_header) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::vector<double>> rows;
  for (int i = 0; i < skip_header; ++i) std::getline(in, line);
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> row;
    while (std::getline(ss, cell, sep))
      if (!cell.empty()) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

void expect_same(const std::vector<std::vector<double>>& rows, const std::vector<Sphere>& s, std::size_t cols) {
  ASSERT_EQ(rows.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    ASSERT_EQ(rows[i].size(), cols);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(rows[i][k], s[i].centre[k], 1e-12);
    EXPECT_NEAR(rows[i][3], s[i].radius, 1e-12);
  }
}

TEST(Exports, TextFormatsParseBack) {
  pb::test::TempDir dir;
  const auto s = some_spheres();
  write_export(dir / "c.csv", ExportFormat::csv, s);
  EXPECT_EQ(pb::test::read_text(dir / "c.csv").substr(0, 24), "x [m],y [m],z [m],r [m]\n");
  expect_same(read_table(dir / "c.csv", ',', 1), s, 4);
  // LIGGGHTS and Yade get the clump about its centre of mass.
  const auto centred = centred_clump(s);
  EXPECT_LT(centred.union_properties.centroid.norm(), 1e-12);
  write_export(dir / "c.liggghts.txt", ExportFormat::liggghts, s);
  expect_same(read_table(dir / "c.liggghts.txt", ' ', 0), centred.spheres, 4);
  write_export(dir / "c.yade.txt", ExportFormat::yade, s);
  const auto yade = read_table(dir / "c.yade.txt", ' ', 0);
  expect_same(yade, centred.spheres, 5);
  for (const auto& r : yade) EXPECT_EQ(r[4], 0.0);  // one clump id
  write_export(dir / "c.edem.csv", ExportFormat::edem, s);
  expect_same(read_table(dir / "c.edem.csv", ',', 1), s, 4);
}

TEST(Exports, VtpParsesBackWithVtk) {
  pb::test::TempDir dir;
  const auto s = some_spheres();
  write_export(dir / "c.vtp", ExportFormat::vtk, s);
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((dir / "c.vtp").c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  ASSERT_EQ(poly->GetNumberOfPoints(), static_cast<vtkIdType>(s.size()));
  vtkDataArray* r = poly->GetPointData()->GetArray("radius");
  ASSERT_NE(r, nullptr);
  for (std::size_t i = 0; i < s.size(); ++i) {
    double p[3];
    poly->GetPoint(i, p);
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(p[k], s[i].centre[k]);
    EXPECT_DOUBLE_EQ(r->GetTuple1(i), s[i].radius);
  }
}

/// The numbers after `key` on the `fix` line of a LIGGGHTS snippet.
TEST(Exports, LiggghtsTemplateCarriesTheExactMassAndInertia) {
  pb::test::TempDir dir;
  const auto s = some_spheres();
  write_export(dir / "c.liggghts.txt", ExportFormat::liggghts, s, 2500.0, "grain.stl");
  const std::string in = pb::test::read_text(dir / "c.liggghts.in");
  const auto c = centred_clump(s);
  EXPECT_NE(in.find("particletemplate/multisphere"), std::string::npos);
  EXPECT_NE(in.find("spheres file c.liggghts.txt"), std::string::npos);
  EXPECT_EQ(pb::test::numbers_after(in, "fix ", "nspheres", 1), std::vector<double>{3});
  const auto mass = pb::test::numbers_after(in, "fix ", "mass", 1);
  ASSERT_EQ(mass.size(), 1u);
  EXPECT_NEAR(mass[0], 2500.0 * c.union_properties.volume, 1e-8 * mass[0]);
  // The union's volume, not the sum of the spheres' (they overlap).
  double sum = 0;
  for (const auto& sp : s) sum += 4.0 / 3.0 * M_PI * std::pow(sp.radius, 3);
  EXPECT_LT(c.union_properties.volume, 0.99 * sum);
  const auto I = pb::test::numbers_after(in, "fix ", "inertia_tensor", 6);
  ASSERT_EQ(I.size(), 6u);
  const Eigen::Matrix3d J = 2500.0 * c.union_properties.inertia;
  const double want[6] = {J(0, 0), J(0, 1), J(0, 2), J(1, 1), J(1, 2), J(2, 2)};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(I[k], want[k], 1e-8 * J.norm()) << k;
  const long seed = std::stol(in.substr(in.find("multisphere ") + 12));
  EXPECT_GT(seed, 10000);
  EXPECT_EQ(pb::next_prime(seed - 1), seed);  // a prime
  EXPECT_EQ(pb::next_prime(10000), 10007);
}

TEST(Exports, LiggghtsRunsTheTemplateWithItsMassAndInertia) {
  const std::string liggghts = pb::test::liggghts_command();
  if (liggghts.empty()) GTEST_SKIP() << "no LIGGGHTS (set PB_LIGGGHTS or run scripts/liggghts_compare.sh once)";
  pb::test::TempDir dir;
  const auto s = some_spheres();
  write_export(dir / "c.liggghts.txt", ExportFormat::liggghts, s, 2500.0);
  pb::test::write_text(dir / "in.test", R"(atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box
create_box 1 domain
neighbor 0.0002 bin
fix m1 all property/global youngsModulus peratomtype 1e7
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-6
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
include c.liggghts.in
fix pdd all particledistribution/discrete 32452843 1 pts1 1.0
region ins block -0.004 0.004 -0.004 0.004 -0.004 0.004 units box
fix ins all insert/pack seed 86028157 distributiontemplate pdd insert_every once overlapcheck yes all_in yes particles_in_region 3 region ins
fix ms all multisphere
run 100
)");
  const std::string cmd = "cd " + dir.path().string() + " && " + liggghts + " -in in.test -log log.txt >out.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << pb::test::read_text(dir / "out.txt");
  const std::string log = pb::test::read_text(dir / "log.txt");
  EXPECT_NE(log.find("inserted 3 particle templates"), std::string::npos) << log;
  const auto c = centred_clump(s);
  const double mass = std::stod(log.substr(log.find("mass = ") + 7));
  EXPECT_NEAR(mass, 2500.0 * c.union_properties.volume, 1e-6 * mass);
  // LIGGGHTS's principal moments: the eigenvalues of the tensor we gave it.
  const std::string label = "Principal moments of inertia_: ";
  const auto at = log.find(label);
  ASSERT_NE(at, std::string::npos);
  std::stringstream ss(log.substr(at + label.size()));
  std::vector<double> moments(3);
  char comma = 0;
  ss >> moments[0] >> comma >> moments[1] >> comma >> moments[2];
  std::sort(moments.begin(), moments.end());
  const Eigen::Vector3d want = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(2500.0 * c.union_properties.inertia).eigenvalues();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(moments[k], want[k], 1e-6 * want[k]) << k;
}

TEST(Exports, YadeScriptIsPythonWithTheClump) {
  if (std::system("python3 -c pass >/dev/null 2>&1") != 0) GTEST_SKIP() << "no python3";
  pb::test::TempDir dir;
  const auto s = some_spheres();
  write_export(dir / "c.yade.txt", ExportFormat::yade, s);
  // Python's own parser, and the literal lists Yade's clumpTemplate receives.
  const std::string script = "import ast, sys\n"
                             "tree = ast.parse(open(sys.argv[1]).read())\n"
                             "vals = {t.targets[0].id: ast.literal_eval(t.value) for t in tree.body\n"
                             "        if isinstance(t, ast.Assign) and t.targets[0].id in ('relRadii', 'relPositions')}\n"
                             "calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, 'attr', '') == 'clumpTemplate']\n"
                             "assert len(calls) == 1 and {k.arg for k in calls[0].keywords} == {'relRadii', 'relPositions'}\n"
                             "for r, p in zip(vals['relRadii'], vals['relPositions']): print(p[0], p[1], p[2], r)\n";
  pb::test::write_text(dir / "check.py", script);
  const std::string cmd = "python3 " + (dir / "check.py").string() + " " + (dir / "c.yade.py").string() + " > " +
                          (dir / "rows.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  expect_same(read_table(dir / "rows.txt", ' ', 0), centred_clump(s).spheres, 4);
}

TEST(Exports, UnknownFormatIsAnError) { EXPECT_THROW(parse_export_format("stl"), pb::Error); }

TEST(Exports, CliWritesClumpJsonAndAllExports) {
  pb::test::TempDir dir;
  TriMesh g = make_test_grain("ellipsoid", 8000);
  scale_mesh(g, 1e-3);
  write_stl_binary(dir / "grain.stl", g, 1e-3);
  const auto out = dir / "grain.clump.json";
  std::string err;
  ASSERT_EQ(pb::test::run_cli("shape " + (dir / "grain.stl").string() + " -n 6 --export csv,liggghts,yade,edem,vtk -o " +
                                  out.string(),
                              &err),
            0)
      << err;
  const auto j = nlohmann::json::parse(pb::test::read_text(out));
  EXPECT_EQ(j["frame"], "principal");
  EXPECT_EQ(j["spheres"].size(), 6u);
  EXPECT_EQ(j["mesh"]["triangles"], static_cast<int>(g.faces.size()));
  EXPECT_NEAR(double(j["quality"]["volume_ratio"]), 1.0, 0.01);
  EXPECT_GT(double(j["clump"]["sphere_volume_sum"]), double(j["clump"]["volume"]));
  const auto spheres = read_clump_spheres(out);
  ASSERT_EQ(spheres.size(), 6u);
  expect_same(read_table(dir / "grain.clump.csv", ',', 1), spheres, 4);
  for (const char* f : {"grain.clump.liggghts.txt", "grain.clump.liggghts.in", "grain.clump.yade.txt", "grain.clump.yade.py",
                        "grain.clump.edem.csv", "grain.clump.vtp"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  // mm vs m units: the same file read as metres is 1000x larger in d_v.
  ASSERT_EQ(pb::test::run_cli("shape " + (dir / "grain.stl").string() + " -n 2 --units m -o " + (dir / "m.json").string()), 0);
  const auto jm = nlohmann::json::parse(pb::test::read_text(dir / "m.json"));
  EXPECT_NEAR(double(jm["mesh"]["equivalent_diameter"]) / double(j["mesh"]["equivalent_diameter"]), 1000.0, 1e-6);
}

}  // namespace
