#include "funcvol/io/atomic_file.h"

#include <gtest/gtest.h>

#include "io_test_support.h"

namespace funcvol::test {
namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(AtomicFile, TargetAppearsOnlyAtCommit) {
  TempDir dir;
  AtomicFile file(dir / "sub" / "a.txt", false);
  EXPECT_EQ(file.temp_path().parent_path(), dir / "sub");
  EXPECT_EQ(file.temp_path().filename().string().rfind(".a.txt.tmp.", 0), 0u);
  write_text(file.temp_path(), "new");
  EXPECT_FALSE(fs::exists(dir / "sub" / "a.txt"));
  file.commit();
  EXPECT_EQ(read_text(dir / "sub" / "a.txt"), "new");
  EXPECT_FALSE(fs::exists(file.temp_path()));
}

TEST(AtomicFile, DestructorWithoutCommitRemovesTheTemporaryAndKeepsTheOldFile) {
  TempDir dir;
  write_text(dir / "a.txt", "old");
  {
    AtomicFile file(dir / "a.txt", true);
    write_text(file.temp_path(), "half");
  }
  EXPECT_EQ(read_text(dir / "a.txt"), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(AtomicFile, ExistingTargetNeedsOverwrite) {
  TempDir dir;
  write_text(dir / "a.txt", "old");
  EXPECT_EQ(error_of([&] { AtomicFile(dir / "a.txt", false); }),
            dir.str("a.txt") + ": exists; use --force to overwrite");
  AtomicFile file(dir / "a.txt", true);
  write_text(file.temp_path(), "new");
  file.commit();
  EXPECT_EQ(read_text(dir / "a.txt"), "new");
}

TEST(AtomicFile, DirectoryReplacesAnExistingDirectoryWhole) {
  TempDir dir;
  fs::create_directories(dir / "d");
  write_text(dir / "d" / "old.txt", "old");
  AtomicFile out(dir / "d", true);
  fs::create_directory(out.temp_path());
  write_text(out.temp_path() / "new.txt", "new");
  out.commit();
  EXPECT_FALSE(fs::exists(dir / "d" / "old.txt"));
  EXPECT_EQ(read_text(dir / "d" / "new.txt"), "new");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(AtomicFile, CommitWithoutWritingIsAnError) {
  TempDir dir;
  AtomicFile file(dir / "a.txt", false);
  EXPECT_NE(error_of([&] { file.commit(); }).find("nothing was written"), std::string::npos);
}

}  // namespace
}  // namespace funcvol::test
