#include "funcvol/io/atomic_path.h"

#include <gtest/gtest.h>

#include "io_test_support.h"

namespace funcvol::test {
namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(AtomicPath, TargetAppearsOnlyAtCommit) {
  TempDir dir;
  AtomicPath file(dir / "sub" / "a.txt", false);
  EXPECT_EQ(file.temp_path().parent_path(), dir / "sub");
  EXPECT_EQ(file.temp_path().filename().string().rfind(".a.txt.tmp.", 0), 0u);
  write_text(file.temp_path(), "new");
  EXPECT_FALSE(fs::exists(dir / "sub" / "a.txt"));
  file.commit();
  EXPECT_EQ(read_text(dir / "sub" / "a.txt"), "new");
  EXPECT_FALSE(fs::exists(file.temp_path()));
}

TEST(AtomicPath, DestructorWithoutCommitRemovesTheTemporaryAndKeepsTheOldFile) {
  TempDir dir;
  write_text(dir / "a.txt", "old");
  {
    AtomicPath file(dir / "a.txt", true);
    write_text(file.temp_path(), "half");
  }
  EXPECT_EQ(read_text(dir / "a.txt"), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(AtomicPath, ExistingTargetNeedsOverwrite) {
  TempDir dir;
  write_text(dir / "a.txt", "old");
  EXPECT_EQ(error_of([&] { AtomicPath(dir / "a.txt", false); }),
            dir.str("a.txt") + ": exists; use --force to overwrite");
  AtomicPath file(dir / "a.txt", true);
  write_text(file.temp_path(), "new");
  file.commit();
  EXPECT_EQ(read_text(dir / "a.txt"), "new");
}

TEST(AtomicPath, DirectoryReplacesAnExistingDirectoryWhole) {
  TempDir dir;
  fs::create_directories(dir / "d");
  write_text(dir / "d" / "old.txt", "old");
  AtomicPath out(dir / "d", true);
  fs::create_directory(out.temp_path());
  write_text(out.temp_path() / "new.txt", "new");
  out.commit();
  EXPECT_FALSE(fs::exists(dir / "d" / "old.txt"));
  EXPECT_EQ(read_text(dir / "d" / "new.txt"), "new");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(AtomicPath, CommitWithoutWritingIsAnError) {
  TempDir dir;
  AtomicPath file(dir / "a.txt", false);
  EXPECT_NE(error_of([&] { file.commit(); }).find("nothing was written"), std::string::npos);
}

}  // namespace
}  // namespace funcvol::test
