// ParameterSet key paths applied to a scenario and to a lab section.
#include <gtest/gtest.h>

#include "pb/core/error.hpp"
#include "pb/dem/scenario.hpp"
#include "pb/lab/heap_profile.hpp"
#include "pb/lab/parameter_set.hpp"

namespace pb::lab {
namespace {

dem::Scenario three_materials() {
  dem::Scenario s;
  for (const char* n : {"BP", "TAED", "perspex"}) s.materials.add({n, 1000, 1e7, 0.25});
  dem::Interaction in;
  in.friction = 0.4;
  s.materials.set_interaction(0, 0, in);
  s.materials.set_interaction(0, 1, in);
  s.materials.set_interaction(1, 1, in);
  s.materials.set_interaction(1, 2, in);
  s.materials.set_interaction(0, 2, in);
  s.shapes.push_back(dem::sphere_shape("TAED", 1e-3));
  s.shapes.push_back(dem::clump_shape("duo", {{{-0.5e-3, 0, 0}, 0.6e-3}, {{0.5e-3, 0, 0}, 0.6e-3}}));
  return s;
}

std::string error_of(const ParameterSet& p, dem::Scenario s) {
  try {
    p.apply(s);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ParameterSet, WildcardsReachExactlyTheMatchingPairs) {
  dem::Scenario s = three_materials();
  ParameterSet().set("interactions[TAED,*].friction", 0.7).apply(s);
  EXPECT_DOUBLE_EQ(s.materials.interaction(1, 1).friction, 0.7);
  EXPECT_DOUBLE_EQ(s.materials.interaction(0, 1).friction, 0.7);
  EXPECT_DOUBLE_EQ(s.materials.interaction(2, 1).friction, 0.7);
  EXPECT_DOUBLE_EQ(s.materials.interaction(0, 0).friction, 0.4);  // BP–BP has no TAED
  EXPECT_DOUBLE_EQ(s.materials.law(1, 0).mu, 0.7);                // the law follows
  ParameterSet().set("interactions[*].rolling_friction", 0.05).apply(s);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (s.materials.has_pair(a, b)) {
        EXPECT_DOUBLE_EQ(s.materials.law(a, b).mu_r, 0.05);
      }
  ParameterSet().set("interactions[BP,BP].restitution", 0.9).apply(s);
  EXPECT_DOUBLE_EQ(s.materials.interaction(0, 0).restitution, 0.9);
  EXPECT_DOUBLE_EQ(s.materials.interaction(0, 1).restitution, 0.5);
}

TEST(ParameterSet, MaterialsAndShapes) {
  dem::Scenario s = three_materials();
  const double E_before = s.materials.law(0, 1).E_star;
  ParameterSet().set("materials.*.shear_modulus", 4e7).set("materials.BP.density", 1500).apply(s);
  EXPECT_DOUBLE_EQ(s.materials.material(0).density, 1500);
  EXPECT_DOUBLE_EQ(s.materials.material(1).density, 1000);
  EXPECT_NEAR(s.materials.law(0, 1).E_star, 4 * E_before, 1e-9 * E_before);  // E* ∝ G at equal ν
  const double v = s.shapes[1].volume;
  ParameterSet().set("shapes.duo.scale", 2.0).apply(s);
  EXPECT_NEAR(s.shapes[1].volume, 8 * v, 1e-12 * v);
  EXPECT_DOUBLE_EQ(s.shapes[0].spheres[0].radius, 1e-3);
}

TEST(ParameterSet, BadPathsAndValuesNameThePath) {
  const dem::Scenario s = three_materials();
  EXPECT_THROW(ParameterSet().set("friction", 0.3), Error);
  EXPECT_THROW(ParameterSet().set("materials.BP.colour", 1), Error);
  EXPECT_THROW(ParameterSet().set("seed", 1.5), Error);
  EXPECT_NE(error_of(ParameterSet().set("interactions[BP,gold].friction", 0.3), s).find("interactions[BP,gold].friction: unknown material 'gold'"),
            std::string::npos);
  dem::Scenario two = s;
  EXPECT_NE(error_of(ParameterSet().set("interactions[perspex,perspex].friction", 0.3), two).find("no interaction"),
            std::string::npos);
  EXPECT_NE(error_of(ParameterSet().set("interactions[BP,TAED].restitution", 1.2), s).find("interactions[BP,TAED].restitution"),
            std::string::npos);
  EXPECT_NE(error_of(ParameterSet().set("materials.TAED.density", -1), s).find("materials.TAED.density"), std::string::npos);
  EXPECT_NE(error_of(ParameterSet().set("shapes.cube.scale", 2), s).find("unknown shape 'cube'"), std::string::npos);
  EXPECT_NE(error_of(ParameterSet().set("shapes.duo.scale", 0.0), s).find("must be > 0"), std::string::npos);
}

TEST(ParameterSet, SectionPathsAndGrid) {
  nlohmann::json section = {{"funnel", {{"top_diameter", 0.05}}}};
  ParameterSet p;
  p.set("heap.funnel.outlet_diameter", 0.012).set("heap.max_time", 2.0);
  p.apply_section(section, "heap");
  EXPECT_EQ(section["funnel"]["outlet_diameter"].get<double>(), 0.012);
  EXPECT_EQ(section["funnel"]["top_diameter"].get<double>(), 0.05);
  EXPECT_EQ(section["max_time"].get<double>(), 2.0);
  EXPECT_THROW(p.apply_section(section, "pack"), Error);
  const auto grid = sweep_grid({parse_sweep("interactions[*].friction=0.1,0.2"), parse_sweep("shapes.duo.scale=1,2,3")});
  ASSERT_EQ(grid.size(), 6u);
  EXPECT_EQ(grid[0].to_json(), (nlohmann::json{{"interactions[*].friction", 0.1}, {"shapes.duo.scale", 1.0}}));
  EXPECT_EQ(grid[5].to_json(), (nlohmann::json{{"interactions[*].friction", 0.2}, {"shapes.duo.scale", 3.0}}));
  EXPECT_THROW(parse_sweep("interactions[*].friction"), Error);
  EXPECT_THROW(parse_sweep("materials.x.y=1"), Error);
  EXPECT_EQ(std::get<std::string>(parse_sweep("shapes.duo.clump=a.json,b.json").values[1]), "b.json");
}

TEST(HeapProfile, LastColumnIsClippedAtTheWall) {
  // A flat layer 5 mm high across a 60 mm box measured in 2.8 mm columns: 22 columns, the
  // last 1.2 mm wide; the area is 60 mm × 5 mm exactly (unclipped: 61.6 mm × 5 mm).
  std::vector<Sphere> layer;
  for (double x = 0.0002; x < 0.06; x += 0.0004) layer.push_back({{x, 0, 0.0048}, 0.0002});
  const HeapProfile p = surface_profile(layer, 0.0, 0.06, 0.0028, 0.0);
  ASSERT_EQ(p.height.size(), 22u);
  EXPECT_NEAR(p.width_of(21), 0.0012, 1e-12);
  EXPECT_NEAR(p.x_of(21), 0.0594, 1e-12);
  EXPECT_NEAR(angle_of_repose(p).area, 0.06 * 0.005, 1e-12);
}

}  // namespace
}  // namespace pb::lab
