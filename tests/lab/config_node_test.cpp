// ConfigNode: typed reads with errors that name the file and key path.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include "pb/core/config_node.hpp"
#include "pb/core/error.hpp"
#include "support/temp_dir.hpp"

namespace pb {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigNode, TypedReadsAndKeyPaths) {
  test::TempDir dir;
  test::write_text(dir / "c.yaml", "a: {b: [1, 2.5, {c: x}], n: 3, q: '4', t: true}\nv: [1, 2, 3]\nnan: .nan\n");
  const ConfigNode root(read_config_file(dir / "c.yaml"), "c.yaml");
  EXPECT_EQ(root.sub("a").integer("n"), 3);
  EXPECT_TRUE(root.sub("a").boolean("t", false));
  EXPECT_EQ(root.vec3("v"), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(root.sub("a").list("b")[1].as_number(), 2.5);
  EXPECT_EQ(error_of([&] { root.sub("a").list("b")[2].text("d"); }), "c.yaml: a.b[2].d: is required");
  EXPECT_EQ(error_of([&] { root.sub("a").number("q"); }), "c.yaml: a.q: must be a number (got \"4\")");  // quoted: text
  EXPECT_EQ(error_of([&] { root.number("nan"); }), "c.yaml: nan: must be finite");
  EXPECT_EQ(error_of([&] { root.sub("a").allow({"b", "n"}); }).substr(0, 30), "c.yaml: a.q: unknown key (allo");
  EXPECT_EQ(error_of([&] { root.sub("v"); }), "c.yaml: v: must be a mapping");
  EXPECT_EQ(root.sub("absent").size(), 0u);
}

TEST(ConfigNode, FileErrorsAreOneLine) {
  test::TempDir dir;
  test::write_text(dir / "dup.yaml", "a: 1\nb: 2\na: 3\n");
  EXPECT_NE(error_of([&] { read_config_file(dir / "dup.yaml"); }).find("line 3: duplicate key 'a'"), std::string::npos);
  test::write_text(dir / "bad.yaml", "a: [1, 2\n");
  EXPECT_NE(error_of([&] { read_config_file(dir / "bad.yaml"); }).find("bad.yaml: line"), std::string::npos);
  EXPECT_NE(error_of([&] { read_config_file(dir.path()); }).find("is a folder"), std::string::npos);
  EXPECT_NE(error_of([&] { read_config_file(dir / "none.yaml"); }).find("cannot read"), std::string::npos);
  // "Billion laughs": nine levels of nine aliases, 9⁹ values from 400 bytes.
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'i'; ++c) {
    const char p = static_cast<char>(c - 1);
    bomb += fmt::format("{0}: &{0} [*{1}, *{1}, *{1}, *{1}, *{1}, *{1}, *{1}, *{1}, *{1}]\n", c, p);
  }
  test::write_text(dir / "bomb.yaml", bomb);
  EXPECT_NE(error_of([&] { read_config_file(dir / "bomb.yaml"); }).find("bomb.yaml: expands to more values"),
            std::string::npos);
  // Ordinary anchors are fine.
  test::write_text(dir / "anchors.yaml", "glass: &g {density: 2500}\nbeads: *g\nbig: *g\n");
  EXPECT_EQ(read_config_file(dir / "anchors.yaml")["big"]["density"], 2500);
}

}  // namespace
}  // namespace pb
