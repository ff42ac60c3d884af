// Every bad-input case of the shape command: one-line pb::Error naming the file and the
// problem; the CLI exits non-zero and writes nothing.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cstdint>
#include <fstream>

#include "pb/core/error.hpp"
#include "pb/shapegen/mass_properties.hpp"
#include "pb/shapegen/mesh_io.hpp"
#include "pb/shapegen/synthetic_grains.hpp"
#include "support/temp_dir.hpp"

namespace {
using namespace pb::shapegen;
using pb::test::TempDir;

std::string ascii_stl(const TriMesh& m, const std::string& override_first = "") {
  std::string s = "solid test\n";
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    s += " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const auto& v = m.vertices[m.faces[f][k]];
      if (f == 0 && k == 0 && !override_first.empty())
        s += "   vertex " + override_first + "\n";
      else
        s += fmt::format("   vertex {} {} {}\n", v.x(), v.y(), v.z());
    }
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid test\n";
}

TriMesh unit_box() { return make_box_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 1, 1)); }

/// Expects load_mesh to throw a one-line pb::Error containing `what` and the file name.
void expect_load_error(const std::filesystem::path& p, const std::string& what, bool repair = false) {
  MeshLoadOptions o;
  o.repair = repair;
  try {
    load_mesh(p, o);
    FAIL() << "expected an error containing '" << what << "'";
  } catch (const pb::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
    EXPECT_NE(msg.find(p.filename().string()), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "multi-line message: " << msg;
  }
}

TEST(MeshInput, AsciiAndBinaryStlLoadWithUnits) {
  TempDir dir;
  pb::test::write_text(dir / "box.stl", ascii_stl(unit_box()));
  MeshLoadOptions mm;  // default: mm
  const auto a = load_mesh(dir / "box.stl", mm);
  EXPECT_EQ(a.faces.size(), 12u);
  EXPECT_EQ(a.vertices.size(), 8u);  // identical vertices joined
  EXPECT_NEAR(mesh_mass_properties(a).volume, 2e-9, 1e-20);
  MeshLoadOptions m;
  m.metres_per_unit = 1.0;
  EXPECT_NEAR(mesh_mass_properties(load_mesh(dir / "box.stl", m)).volume, 2.0, 1e-12);
  MeshLoadOptions um;
  um.metres_per_unit = 1e-6;
  EXPECT_NEAR(mesh_mass_properties(load_mesh(dir / "box.stl", um)).volume, 2e-18, 1e-29);

  TriMesh g = make_test_grain("peanut", 5000);
  scale_mesh(g, 1e-3);
  write_stl_binary(dir / "g.stl", g, 1e-3);
  const auto b = load_mesh(dir / "g.stl", mm);
  EXPECT_EQ(b.faces.size(), g.faces.size());
  EXPECT_NEAR(mesh_mass_properties(b).volume / mesh_mass_properties(g).volume, 1.0, 1e-5);
}

TEST(MeshInput, MissingEmptyAndNonMeshFiles) {
  TempDir dir;
  expect_load_error(dir / "nothere.stl", "does not exist");
  pb::test::write_text(dir / "empty.stl", "");
  expect_load_error(dir / "empty.stl", "empty");
  pb::test::write_text(dir / "solid.stl", "solid nothing\nendsolid nothing\n");
  expect_load_error(dir / "solid.stl", "solid.stl");
  pb::test::write_text(dir / "text.stl", "this is certainly not a mesh file, just some words\n");
  expect_load_error(dir / "text.stl", "text.stl");
}

// Headers that claim more than the file holds are refused before anything is allocated
// (assimp reserves the declared counts), and only the mesh formats meant are read.
TEST(MeshInput, HeadersClaimingMoreThanTheFileAndOtherFormats) {
  TempDir dir;
  pb::test::write_text(dir / "bomb.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n"
                                         "property float x\nproperty float y\nproperty float z\nelement face 1\n"
                                         "property list uchar int vertex_indices\nend_header\n");
  expect_load_error(dir / "bomb.ply", "declares 1000000000 vertices");
  pb::test::write_text(dir / "bomb.off", "OFF\n500000000 2 0\n0 0 0\n");
  expect_load_error(dir / "bomb.off", "declares 500000000 vertices");
  pb::test::write_text(dir / "scene.dae", "<COLLADA/>");
  expect_load_error(dir / "scene.dae", "not a mesh file this reads");
  // A well-formed PLY still loads.
  std::string ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  pb::test::write_text(dir / "tet.ply", ply);
  MeshLoadOptions o;
  EXPECT_NEAR(mesh_mass_properties(load_mesh(dir / "tet.ply", o)).volume, 1e-9 / 6, 1e-15);
}

TEST(MeshInput, TruncatedBinaryStl) {
  TempDir dir;
  TriMesh g = make_test_grain("sphere", 2000);
  write_stl_binary(dir / "full.stl", g, 1.0);
  const std::string bytes = pb::test::read_text(dir / "full.stl");
  pb::test::write_text(dir / "cut.stl", bytes.substr(0, bytes.size() / 2));
  expect_load_error(dir / "cut.stl", "cut.stl");
}

TEST(MeshInput, NonFiniteCoordinates) {
  TempDir dir;
  pb::test::write_text(dir / "nan.stl", ascii_stl(unit_box(), "nan 0 0"));
  expect_load_error(dir / "nan.stl", "non-finite");
  // Binary STL with an infinite coordinate.
  write_stl_binary(dir / "inf.stl", unit_box(), 1.0);
  std::string bytes = pb::test::read_text(dir / "inf.stl");
  const float inf = std::numeric_limits<float>::infinity();
  std::memcpy(&bytes[84 + 12], &inf, 4);
  pb::test::write_text(dir / "inf.stl", bytes);
  expect_load_error(dir / "inf.stl", "non-finite");
}

TEST(MeshInput, OpenMeshNamesBorderEdgesAndRepairFillsTheHole) {
  TempDir dir;
  TriMesh open = unit_box();
  open.faces.pop_back();
  pb::test::write_text(dir / "open.stl", ascii_stl(open));
  expect_load_error(dir / "open.stl", "not closed (3 border edges); use --repair");
  MeshLoadOptions o;
  o.metres_per_unit = 1.0;
  o.repair = true;
  MeshReport r;
  const auto fixed = load_mesh(dir / "open.stl", o, &r);
  EXPECT_EQ(r.filled_holes, 1);
  EXPECT_NEAR(mesh_mass_properties(fixed).volume, 2.0, 1e-9);
}

TEST(MeshInput, InwardAndInconsistentOrientationIsFixed) {
  TempDir dir;
  MeshLoadOptions o;
  o.metres_per_unit = 1.0;
  TriMesh inward = unit_box();
  for (auto& f : inward.faces) std::swap(f[1], f[2]);
  pb::test::write_text(dir / "inward.stl", ascii_stl(inward));
  MeshReport r1;
  EXPECT_NEAR(mesh_mass_properties(load_mesh(dir / "inward.stl", o, &r1)).volume, 2.0, 1e-12);
  EXPECT_EQ(r1.reoriented_faces, 12);

  TriMesh one = unit_box();
  std::swap(one.faces[5][1], one.faces[5][2]);
  pb::test::write_text(dir / "one.stl", ascii_stl(one));
  MeshReport r2;
  EXPECT_NEAR(mesh_mass_properties(load_mesh(dir / "one.stl", o, &r2)).volume, 2.0, 1e-12);
  EXPECT_EQ(r2.reoriented_faces, 1);
}

TEST(MeshInput, ZeroVolumeDegenerateAndNonManifold) {
  TempDir dir;
  // A tetrahedron squashed flat: closed and manifold, zero volume.
  const TriMesh flat = make_tetrahedron_mesh({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 0});
  pb::test::write_text(dir / "flat.stl", ascii_stl(flat));
  expect_load_error(dir / "flat.stl", "zero volume");

  TriMesh degenerate = unit_box();
  degenerate.vertices.push_back({1, 0, 0});  // midpoint of edge 0-1
  degenerate.faces.push_back({0, 1, 8});      // zero-area sliver
  pb::test::write_text(dir / "degenerate.stl", ascii_stl(degenerate));
  expect_load_error(dir / "degenerate.stl", "degenerate");

  TriMesh nm = unit_box();
  nm.vertices.push_back({1, 0.5, -1});
  nm.faces.push_back({0, 1, 8});  // a fin on edge 0-1: three faces share it
  nm.faces.push_back({1, 0, 8});
  pb::test::write_text(dir / "fin.stl", ascii_stl(nm));
  expect_load_error(dir / "fin.stl", "not manifold");
}

TEST(MeshInput, SelfIntersectionIsOnlyAWarning) {
  TempDir dir;
  // Two overlapping boxes in one file: closed and manifold, but the surfaces cross.
  TriMesh two = unit_box();
  const TriMesh other = make_box_mesh(Eigen::Vector3d(1, 0.5, 0.5), Eigen::Vector3d(3, 1.5, 1.5));
  pb::append_mesh(two, other);
  pb::test::write_text(dir / "two.stl", ascii_stl(two));
  MeshLoadOptions o;
  o.metres_per_unit = 1.0;
  MeshReport r;
  const auto m = load_mesh(dir / "two.stl", o, &r);
  EXPECT_TRUE(r.self_intersecting);
  EXPECT_EQ(m.faces.size(), 24u);
  EXPECT_FALSE(r.warnings.empty());
}

TEST(MeshInput, CliFailsCleanlyAndWritesNothing) {
  TempDir dir;
  TriMesh open = unit_box();
  open.faces.pop_back();
  pb::test::write_text(dir / "open.stl", ascii_stl(open));
  pb::test::write_text(dir / "bad.stl", "garbage");
  for (const char* name : {"open.stl", "bad.stl", "missing.stl"}) {
    std::string err;
    const auto out = dir / "out.json";
    const int rc = pb::test::run_cli(fmt::format("shape {} -n 3 -o {}", (dir / name).string(), out.string()), &err);
    EXPECT_NE(rc, 0) << name;
    EXPECT_FALSE(std::filesystem::exists(out)) << name;
    EXPECT_NE(err.find("error"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
  std::string err;
  EXPECT_NE(pb::test::run_cli(fmt::format("shape {} -n 3 --units furlong", (dir / "open.stl").string()), &err), 0);
  EXPECT_NE(err.find("furlong"), std::string::npos) << err;
  // An output folder that does not exist is refused before the clump is computed: the error
  // comes before the mesh is even read (the mesh here is broken, and that is not reported).
  EXPECT_NE(pb::test::run_cli(fmt::format("shape {} -n 3 -o {}", (dir / "bad.stl").string(), (dir / "nowhere" / "x.json").string()),
                              &err), 0);
  EXPECT_NE(err.find("directory '" + (dir / "nowhere").string() + "' does not exist"), std::string::npos) << err;
}

}  // namespace
