// Each export format parses back to the same spheres.
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pb/core/error.hpp"
#include "pb/shapegen/clump_io.hpp"
#include "pb/shapegen/mesh_io.hpp"
#include "pb/shapegen/synthetic_grains.hpp"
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
  write_export(dir / "c.liggghts.txt", ExportFormat::liggghts, s);
  expect_same(read_table(dir / "c.liggghts.txt", ' ', 0), s, 4);
  write_export(dir / "c.yade.txt", ExportFormat::yade, s);
  const auto yade = read_table(dir / "c.yade.txt", ' ', 0);
  expect_same(yade, s, 5);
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
  for (const char* f : {"grain.clump.liggghts.txt", "grain.clump.yade.txt", "grain.clump.edem.csv", "grain.clump.vtp"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  // mm vs m units: the same file read as metres is 1000x larger in d_v.
  ASSERT_EQ(pb::test::run_cli("shape " + (dir / "grain.stl").string() + " -n 2 --units m -o " + (dir / "m.json").string()), 0);
  const auto jm = nlohmann::json::parse(pb::test::read_text(dir / "m.json"));
  EXPECT_NEAR(double(jm["mesh"]["equivalent_diameter"]) / double(j["mesh"]["equivalent_diameter"]), 1000.0, 1e-6);
}

}  // namespace
