// Tables name their units in the header; a reader takes SI, converts length units, and
// refuses a unit it cannot use rather than reading it 1000× off.
#include <gtest/gtest.h>

#include "pb/core/csv.hpp"
#include "pb/core/error.hpp"
#include "pb/core/state_tables.hpp"
#include "support/temp_dir.hpp"

namespace pb {
namespace {

TEST(CsvUnits, ColumnsMatchWithOrWithoutAUnit) {
  test::TempDir dir;
  test::write_text(dir / "a.csv", "particle,material,x [m],y,z [mm],r [um]\n3,g,0.5,0.25,500,250\n");
  const auto rows = state::read_spheres_table(dir / "a.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_DOUBLE_EQ(rows[0].x.x(), 0.5);
  EXPECT_DOUBLE_EQ(rows[0].x.y(), 0.25);
  EXPECT_DOUBLE_EQ(rows[0].x.z(), 0.5);     // 500 mm
  EXPECT_DOUBLE_EQ(rows[0].r, 250e-6);      // 250 µm
}

TEST(CsvUnits, AWrongUnitIsRefusedNamingTheColumn) {
  test::TempDir dir;
  test::write_text(dir / "b.csv", "particle,material,x,y,z,r [kg]\n3,g,0.5,0.25,0.5,0.001\n");
  try {
    state::read_spheres_table(dir / "b.csv");
    FAIL() << "accepted r in kg";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'r [kg]'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("b.csv"), std::string::npos) << e.what();
  }
  // A prefix of another column's name is not that column.
  test::write_text(dir / "c.csv", "xx [m],y\n1,2\n");
  EXPECT_FALSE(CsvTable::read(dir / "c.csv").has_column("x"));
}

TEST(CsvUnits, WrittenHeadersReadBack) {
  // The headers powderbench writes name SI units and are read by its own readers.
  test::TempDir dir;
  test::write_text(dir / "s.csv", std::string(state::kSpheresHeader) + "\n1,g,1,2,3,0.5\n");
  EXPECT_DOUBLE_EQ(state::read_spheres_table(dir / "s.csv")[0].r, 0.5);
  test::write_text(dir / "p.csv", std::string(state::kParticlesHeader) + "\n1,ball,g,1,2,3,1,0,0,0,0,0,0,0,0,0,0.001,1\n");
  const auto p = state::read_particles_table(dir / "p.csv");
  EXPECT_DOUBLE_EQ(p[0].x.z(), 3.0);
  EXPECT_DOUBLE_EQ(p[0].mass, 0.001);
}

}  // namespace
}  // namespace pb
