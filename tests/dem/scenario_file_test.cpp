// Scenario files: the documented keys load; bad input names the file and key.
#include <gtest/gtest.h>

#include "pb/core/error.hpp"
#include "pb/core/mesh_file.hpp"
#include "pb/dem/scenario.hpp"
#include "support/temp_dir.hpp"

namespace {
using namespace pb::dem;

const char* kGood = R"(seed: 3
gravity: [0, 0, -9.81]
time_step: {rayleigh_fraction: 0.2}
duration: 0.01
materials:
  glass: {density: 2500, shear_modulus: 1.0e7, poisson: 0.25}
  perspex: {density: 1190, shear_modulus: 1.0e8, poisson: 0.3}
interactions:
  - {pair: [glass, glass], restitution: 0.3, friction: 0.5, rolling_friction: 0.05}
  - {pair: [glass, perspex], restitution: 0.5, friction: 0.3}
shapes:
  bead: {sphere: 0.5e-3}
  duo: {spheres: [[-0.2e-3, 0, 0, 0.4e-3], [0.2e-3, 0, 0, 0.4e-3]]}
particles:
  - {shape: bead, material: glass, position: [0, 0, 0.002], velocity: [0, 0, -0.1]}
factories:
  - {shape: duo, material: glass, count: 5, region: {box: {min: [-0.004, -0.004, 0.005], max: [0.004, 0.004, 0.01]}}}
walls:
  - {box: {min: [-0.005, -0.005, 0], max: [0.005, 0.005, 0.02]}, material: perspex}
  - {rectangle: {corner: [-0.004, -0.004, 0.001], edge1: [0.008, 0, 0], edge2: [0, 0.008, 0]}, material: perspex}
  - {plane: {point: [0, 0, 0], normal: [0, 0, 1]}, material: perspex,
     motion: {type: vibrate, amplitude: 0.001, frequency: 8, axis: [0, 0, 1]}}
output: {every: 0.005, vtk: true, csv: true, checkpoint_every: 0.005}
)";

Scenario load_text(const pb::test::TempDir& dir, const std::string& text) {
  pb::test::write_text(dir / "s.yaml", text);
  return load_scenario(dir / "s.yaml");
}

void expect_error(const pb::test::TempDir& dir, const std::string& text, const std::string& needle) {
  try {
    load_text(dir, text);
    FAIL() << "expected an error containing " << needle;
  } catch (const pb::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    EXPECT_NE(msg.find("s.yaml"), std::string::npos) << msg;
  }
}

std::string replace(std::string s, const std::string& a, const std::string& b) {
  const auto p = s.find(a);
  EXPECT_NE(p, std::string::npos) << a;
  return s.replace(p, a.size(), b);
}

TEST(ScenarioFile, TheDocumentedKeysLoad) {
  pb::test::TempDir dir;
  const Scenario s = load_text(dir, kGood);
  EXPECT_EQ(s.seed, 3u);
  EXPECT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.shapes.size(), 2u);
  EXPECT_LT(s.shapes[1].volume, 2 * 4.0 / 3.0 * 3.14159265 * std::pow(0.4e-3, 3));  // union, not the sum
  EXPECT_EQ(s.particles.size(), 1u);
  EXPECT_EQ(s.factories[0].count, 5);
  EXPECT_EQ(s.walls[2].motion.kind, Motion::Kind::vibrate);
  EXPECT_EQ(s.walls[1].kind, Wall::Kind::mesh);  // a rectangle is a two-triangle mesh
  EXPECT_EQ(s.walls[1].mesh.faces.size(), 2u);
  EXPECT_GT(resolve_time_step(s), 0.0);
  EXPECT_TRUE(s.substep_normal);  // the default
  EXPECT_FALSE(load_text(dir, replace(kGood, "seed: 3", "seed: 3\nnormal_integration: verlet")).substep_normal);
  EXPECT_FALSE(s.sphere_orientation);  // the default: a sphere's orientation is not integrated
  EXPECT_TRUE(load_text(dir, replace(kGood, "seed: 3", "seed: 3\nsphere_orientation: true")).sphere_orientation);
  // Rayleigh step of the smallest element sphere (0.4 mm), thesis eq. 3.3.
  EXPECT_NEAR(resolve_time_step(s), 0.2 * rayleigh_time(0.4e-3, s.materials.material(0)), 1e-15);
}

TEST(ScenarioFile, JsonLoadsToo) {
  pb::test::TempDir dir;
  pb::test::write_text(dir / "s.json", R"({"time_step": 1e-6, "duration": 0.001,
    "materials": {"m": {"density": 1000, "shear_modulus": 1e7, "poisson": 0.25}},
    "interactions": [{"pair": ["m", "m"], "restitution": 0.5, "friction": 0.5}],
    "shapes": {"s": {"sphere": 0.001}},
    "particles": [{"shape": "s", "material": "m", "position": [0, 0, 0]}]})");
  EXPECT_EQ(load_scenario(dir / "s.json").particles.size(), 1u);
}

// A clump sphere inside another (a duplicate, a buried one) adds no shape but would double
// contacts and the contact stiffness: the reader leaves it out.
TEST(ScenarioFile, ClumpSpheresInsideOthersAreLeftOut) {
  pb::test::TempDir dir;
  pb::test::write_text(dir / "s.yaml", R"(time_step: 1e-6
duration: 0.001
materials: {m: {density: 1000, shear_modulus: 1e7, poisson: 0.25}}
interactions: [{pair: [m, m], restitution: 0.5, friction: 0.5}]
shapes:
  c: {spheres: [[0, 0, 0, 1e-3], [0, 0, 0, 1e-3], [1.5e-3, 0, 0, 1e-3], [0.2e-3, 0, 0, 0.5e-3], [1.5e-3, 0, 0, 1e-3]]}
particles: [{shape: c, material: m, position: [0, 0, 0]}]
)");
  const Scenario s = load_scenario(dir / "s.yaml");
  ASSERT_EQ(s.shapes.size(), 1u);
  EXPECT_EQ(s.shapes[0].spheres.size(), 2u);
}

TEST(ScenarioFile, RotatingWallsLoadAndBadRotationsAreNamed) {
  pb::test::TempDir dir;
  const std::string rpm = "motion: {rotate: {axis: [0, 0, 2], point: [0, 0, 0], rpm: 30, start: 0.5}}";
  const Scenario s = load_text(dir, replace(kGood, "motion: {type: vibrate, amplitude: 0.001, frequency: 8, axis: [0, 0, 1]}", rpm));
  const Spin& sp = s.walls[2].motion.spin;
  EXPECT_EQ(s.walls[2].motion.kind, Motion::Kind::none);
  EXPECT_EQ(sp.axis, Eigen::Vector3d::UnitZ());  // normalised
  ASSERT_EQ(sp.rate.size(), 1u);
  EXPECT_DOUBLE_EQ(sp.rate[0][0], 0.5);
  EXPECT_DOUBLE_EQ(sp.rate[0][1], 30 * 2 * M_PI / 60);
  const Scenario t = load_text(dir, replace(kGood, "axis: [0, 0, 1]}", "axis: [0, 0, 1], rotate: {axis: [0, 0, 1], table: [[0, 0], [1, 60]]}}"));
  EXPECT_EQ(t.walls[2].motion.kind, Motion::Kind::vibrate);  // vibrating and turning
  EXPECT_DOUBLE_EQ(t.walls[2].motion.spin.rate_at(0.5), M_PI);
  const std::string vib = "motion: {type: vibrate, amplitude: 0.001, frequency: 8, axis: [0, 0, 1]}";
  expect_error(dir, replace(kGood, vib, "motion: {rotate: {axis: [1, 0, 0], rpm: 30}}"),
               "walls[2].motion.rotate: an infinite plane turns only about its normal");
  expect_error(dir, replace(kGood, vib, "motion: {rotate: {axis: [0, 0, 1], rpm: 30, table: [[0, 1]]}}"),
               "give exactly one of rpm");
  expect_error(dir, replace(kGood, vib, "motion: {rotate: {axis: [0, 0, 1], table: [[1, 1], [0, 2]]}}"),
               "times must increase");
  expect_error(dir, replace(kGood, vib, "motion: {rotate: {axis: [0, 0, 0], rpm: 3}}"), "axis: must be a non-zero vector");
  expect_error(dir, replace(kGood, "material: perspex}\n  - {rectangle", "material: perspex, motion: {rotate: {axis: [0, 0, 1], rpm: 1}}}\n  - {rectangle"),
               "a box wall cannot rotate");
}

TEST(ScenarioFile, BadInputNamesFileAndKey) {
  pb::test::TempDir dir;
  expect_error(dir, replace(kGood, "seed: 3", "seed: 3\ncolour: red"), "colour: unknown key");
  expect_error(dir, replace(kGood, "duration: 0.01", "duration: soon"), "duration: must be a number");
  expect_error(dir, replace(kGood, "seed: 3", "seed: 3\nnormal_integration: rk4"),
               "normal_integration: must be substeps or verlet, not 'rk4'");
  expect_error(dir, replace(kGood, "seed: 3", "seed: 3\nsphere_orientation: 1"), "sphere_orientation: must be true or false");
  // A byte that is not UTF-8 (found by fuzz_scenario: it reached the error message as an
  // "internal error" from the JSON library).
  expect_error(dir, replace(kGood, "duration: 0.01", "duration: \x85.01"), "not UTF-8 text");
  // A map as a key (fuzz_scenario: yaml-cpp's "bad conversion" escaped as an internal error).
  expect_error(dir, replace(kGood, "duration: 0.01", "duration: 0.01\n{a: 1}: 2"), "a key must be a plain name");
  expect_error(dir, replace(kGood, "duration: 0.01", "duration: .nan"), "duration: must be finite");
  expect_error(dir, replace(kGood, "  - {pair: [glass, perspex], restitution: 0.5, friction: 0.3}\n", ""),
               "[glass, perspex]");
  expect_error(dir, replace(kGood, "material: perspex}", "material: steel}"), "unknown material 'steel'");
  expect_error(dir, replace(kGood, "restitution: 0.3", "restitution: 1.5"), "restitution must be in (0, 1]");
  expect_error(dir, replace(kGood, "shape: bead", "shape: cube"), "unknown shape 'cube'");
  expect_error(dir, replace(kGood, "position: [0, 0, 0.002]", "position: [0, 0]"), "particles[0].position");
  expect_error(dir, replace(kGood, "{sphere: 0.5e-3}", "{sphere: -1}"), "radius must be > 0");
  expect_error(dir, replace(kGood, "poisson: 0.25}", "poisson: 0.7}"), "poisson must be in");
  expect_error(dir, replace(kGood, "type: vibrate", "type: wobble"), "'wobble' is not a motion");
  expect_error(dir, "duration: [1, 2\n", "line");
  expect_error(dir, replace(kGood, "{shape: duo, material: glass, count: 5,", "{shape: duo, material: glass, count: 5, mass_rate: 1,"),
               "not both");
  expect_error(dir, replace(kGood, "material: glass, count: 5,", "material: glass, count: 1e12,"), "factories[0].count: 1000000000000 bodies is more than");
  expect_error(dir, replace(kGood, "material: glass, count: 5,", "material: glass, mass_rate: 1e30, total_mass: 1e30,"),
               "factories[0].total_mass: 1e+30 kg is");
  pb::test::write_text(dir / "m.yaml", replace(kGood, "walls:\n", "walls:\n  - {mesh: nothere.stl, units: mm, material: perspex}\n"));
  try {
    load_scenario(dir / "m.yaml");
    FAIL();
  } catch (const pb::Error& e) {
    EXPECT_NE(std::string(e.what()).find("nothere.stl"), std::string::npos) << e.what();
  }
}

// STL carries no unit: a mesh wall must name it, and a mesh far too small or too large for
// the particles (an mm file read as metres) is named in a warning.
TEST(ScenarioFile, MeshWallsNameTheirUnitsAndImplausibleSizesAreWarned) {
  pb::test::TempDir dir;
  pb::TriMesh box;
  box.vertices = {{0, 0, 0}, {100, 0, 0}, {0, 100, 0}, {0, 0, 100}};  // a 100-unit tetrahedron
  box.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  pb::write_stl_binary(dir / "tet.stl", box, 1.0);
  expect_error(dir, replace(kGood, "walls:\n", "walls:\n  - {mesh: tet.stl, material: perspex}\n"), "walls[0].units: missing");
  const Scenario mm = load_text(dir, replace(kGood, "walls:\n", "walls:\n  - {mesh: tet.stl, units: mm, material: perspex}\n"));
  EXPECT_TRUE(implausible_wall_sizes(mm).empty());  // 100 mm against 1 mm particles
  const Scenario m = load_text(dir, replace(kGood, "walls:\n", "walls:\n  - {mesh: tet.stl, units: m, material: perspex}\n"));
  const auto big = implausible_wall_sizes(m);
  ASSERT_EQ(big.size(), 1u);
  EXPECT_NE(big[0].find("walls[0]: the mesh is 100 m across"), std::string::npos) << big[0];
  const Scenario um = load_text(dir, replace(kGood, "walls:\n", "walls:\n  - {mesh: tet.stl, units: um, material: perspex}\n"));
  ASSERT_EQ(implausible_wall_sizes(um).size(), 1u);
  EXPECT_NE(implausible_wall_sizes(um)[0].find("less than one"), std::string::npos);
}

}  // namespace
