#include "pb/core/atomic_file.hpp"

#include <gtest/gtest.h>
#include <fmt/format.h>

#include "pb/core/error.hpp"
#include "pb/core/units.hpp"
#include "support/temp_dir.hpp"

namespace {

std::size_t entries(const std::filesystem::path& dir) {
  return std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator());
}

TEST(AtomicFile, WritesContentAndLeavesNoTemporary) {
  pb::test::TempDir dir;
  pb::write_file_atomic(dir / "a.json", "{\"x\": 1}\n");
  EXPECT_EQ(pb::test::read_text(dir / "a.json"), "{\"x\": 1}\n");
  EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(AtomicFile, FailedWriterKeepsOldFileAndRemovesTemporary) {
  pb::test::TempDir dir;
  pb::write_file_atomic(dir / "a.txt", "old");
  EXPECT_THROW(pb::write_file_atomic(dir / "a.txt",
                                     [](std::ostream& os) {
                                       os << "partial";
                                       throw pb::Error("boom");
                                     }),
               pb::Error);
  EXPECT_EQ(pb::test::read_text(dir / "a.txt"), "old");
  EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(AtomicFile, TemporariesOfDeadWritersAreRemovedOthersKept) {
  pb::test::TempDir dir;
  pb::test::write_text(dir / ".ck.tmp999999999-3.bin", "killed mid-write");           // no such process
  const std::string live = fmt::format(".ck.tmp{}-0.bin", 1);                        // init: alive
  pb::test::write_text(dir / live, "a write in flight");
  pb::test::write_text(dir / "notes.tmp999999999-1", "not a temporary sibling");      // no leading dot
  pb::write_file_atomic(dir / "a.txt", "new");
  EXPECT_FALSE(std::filesystem::exists(dir / ".ck.tmp999999999-3.bin"));
  EXPECT_TRUE(std::filesystem::exists(dir / live));
  EXPECT_TRUE(std::filesystem::exists(dir / "notes.tmp999999999-1"));
}

TEST(AtomicFile, MissingDirectoryIsAClearError) {
  pb::test::TempDir dir;
  try {
    pb::write_file_atomic(dir / "no/such/dir/a.txt", "x");
    FAIL() << "expected pb::Error";
  } catch (const pb::Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

TEST(Units, LengthUnits) {
  EXPECT_DOUBLE_EQ(pb::length_unit_to_metres("m"), 1.0);
  EXPECT_DOUBLE_EQ(pb::length_unit_to_metres("mm"), 1e-3);
  EXPECT_DOUBLE_EQ(pb::length_unit_to_metres("um"), 1e-6);
  EXPECT_THROW(pb::length_unit_to_metres("inch"), pb::Error);
}

}  // namespace
