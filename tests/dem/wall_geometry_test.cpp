// The walls as ParaView sees them: planes and cylinders cut to the scene with the right
// areas, and a moving wall written where the contact law has it at each snapshot.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <numbers>

#include "dem_fixtures.hpp"
#include "pb/dem/run.hpp"
#include "pb/dem/wall_geometry.hpp"
#include "support/temp_dir.hpp"

namespace pb::dem {
namespace {

const Eigen::AlignedBox3d kUnitBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());

TEST(WallGeometry, APlaneIsItsCrossSectionOfTheScene) {
  EXPECT_NEAR(surface_area(wall_surface(test::plane_wall({0.5, 0.5, 0.3}, {0, 0, 1}), kUnitBox)), 1.0, 1e-12);
  // x + z = 1 cuts the cube in a 1 × √2 rectangle.
  EXPECT_NEAR(surface_area(wall_surface(test::plane_wall({0.5, 0.5, 0.5}, {1, 0, 1}), kUnitBox)), std::sqrt(2.0), 1e-12);
  // x + y + z = 1.5 cuts it in the regular hexagon of side √2/2.
  EXPECT_NEAR(surface_area(wall_surface(test::plane_wall({0.5, 0.5, 0.5}, {1, 1, 1}), kUnitBox)),
              3 * std::sqrt(3.0) / 2 * 0.5, 1e-12);
  EXPECT_TRUE(wall_surface(test::plane_wall({0, 0, 2}, {0, 0, 1}), kUnitBox).faces.empty());  // misses the scene
}

TEST(WallGeometry, ACylinderSpansTheSceneAlongItsAxis) {
  Wall w;
  w.kind = Wall::Kind::cylinder;
  w.point = {0.5, 0.5, 0};
  w.normal = {0, 0, 1};
  w.radius = 0.2;
  const TriMesh m = wall_surface(w, kUnitBox);
  Eigen::Vector3d lo, hi;
  mesh_bounds(m, lo, hi);
  EXPECT_NEAR(lo.z(), 0.0, 1e-12);
  EXPECT_NEAR(hi.z(), 1.0, 1e-12);
  for (const auto& v : m.vertices) EXPECT_NEAR(std::hypot(v.x() - 0.5, v.y() - 0.5), 0.2, 1e-12);
  // The 64-sided prism: its perimeter times the length.
  EXPECT_NEAR(surface_area(m), 64 * 2 * 0.2 * std::sin(std::numbers::pi / 64) * 1.0, 1e-12);
}

/// Reads a VTP and returns its polydata (kept alive by the reader).
vtkPolyData* read_vtp(vtkXMLPolyDataReader* reader, const std::filesystem::path& p) {
  reader->SetFileName(p.c_str());
  reader->Update();
  return reader->GetOutput();
}

TEST(WallGeometry, AVibratingWallIsWrittenAtItsDisplacementInEachFrame) {
  Scenario s = test::base_scenario(Interaction{});
  Wall floor = test::plane_wall({0, 0, 0}, {0, 0, 1});
  floor.name = "shaker";
  floor.motion.kind = Motion::Kind::vibrate;
  floor.motion.amplitude = 1e-3;
  floor.motion.frequency = 10;
  floor.motion.axis = {0, 0, 1};
  Wall side;
  side.kind = Wall::Kind::box;
  side.min = {-0.01, -0.01, -0.005};
  side.max = {0.01, 0.01, 0.02};
  s.walls = {floor, side};
  s.domain = Eigen::AlignedBox3d(Eigen::Vector3d(-0.01, -0.01, -0.005), Eigen::Vector3d(0.01, 0.01, 0.02));
  Particle p;
  p.shape = 0;
  p.position = {0, 0, 0.005};
  s.particles = {p};
  s.duration = 0.1;
  s.output.every = 0.025;  // a quarter period apart: the floor at 0, +A, 0, −A, 0
  s.output.csv = false;
  pb::test::TempDir dir;
  RunOptions o;
  o.out_dir = dir.path();
  o.progress = false;
  o.threads = 1;
  run_scenario(s, o);
  const std::string pvd = pb::test::read_text(dir / "walls.pvd");
  int frames = 0;
  for (std::size_t k = pvd.find("<DataSet"); k != std::string::npos; k = pvd.find("<DataSet", k + 1)) ++frames;
  EXPECT_EQ(frames, 5);
  const double expected[5] = {0, 1e-3, 0, -1e-3, 0};
  for (int f = 0; f < 5; ++f) {
    vtkNew<vtkXMLPolyDataReader> reader;
    vtkPolyData* poly = read_vtp(reader, dir / fmt::format("walls_{:06d}.vtp", f));
    auto* wall = poly->GetCellData()->GetArray("wall");
    ASSERT_NE(wall, nullptr);
    ASSERT_EQ(poly->GetNumberOfCells(), wall->GetNumberOfTuples());
    // The floor's triangles (wall 0) lie at its displacement; the box's 12 follow.
    int floor_cells = 0, box_cells = 0;
    for (vtkIdType c = 0; c < poly->GetNumberOfCells(); ++c) {
      if (wall->GetTuple1(c) != 0) {
        ++box_cells;
        continue;
      }
      ++floor_cells;
      double pt[3];
      poly->GetPoint(poly->GetCell(c)->GetPointId(0), pt);
      EXPECT_NEAR(pt[2], expected[f], 2e-6) << "frame " << f;  // the frame's time is within a step of the grid
    }
    EXPECT_GT(floor_cells, 0);
    EXPECT_EQ(box_cells, 12);
    auto* names = vtkStringArray::SafeDownCast(poly->GetFieldData()->GetAbstractArray("wall_names"));
    ASSERT_NE(names, nullptr);
    ASSERT_EQ(names->GetNumberOfValues(), 2);
    EXPECT_EQ(names->GetValue(0), "shaker");
    EXPECT_EQ(names->GetValue(1), "wall 1");
  }
}

}  // namespace
}  // namespace pb::dem
