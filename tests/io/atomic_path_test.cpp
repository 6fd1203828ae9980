#include "funcvol/io/atomic_path.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>

#include "funcvol/io/atomic_file.h"

#include "io_test_support.h"

namespace funcvol::test {
namespace {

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

// Every writer treats a missing parent directory alike: created for the output, and removed
// again, while empty, when the output does not happen. A directory that was there stays.
TEST(AtomicPath, MissingParentsAreCreatedAndRemovedAgainWhenNothingIsCommitted) {
  TempDir dir;
  {
    AtomicFile file(dir / "a" / "b" / "x.bin", false);
    file.write({reinterpret_cast<const std::uint8_t*>("abc"), 3});
    EXPECT_TRUE(fs::is_directory(dir / "a" / "b"));
  }  // not committed
  EXPECT_FALSE(fs::exists(dir / "a"));
  {
    AtomicPath path(dir / "c" / "d" / "y.txt", false);
    write_text(path.temp_path(), "y");
  }
  EXPECT_FALSE(fs::exists(dir / "c"));
  fs::create_directories(dir / "kept");
  { AtomicFile file(dir / "kept" / "new" / "z.bin", false); }
  EXPECT_TRUE(fs::is_directory(dir / "kept"));  // not ours: stays
  EXPECT_FALSE(fs::exists(dir / "kept" / "new"));
  {
    AtomicFile file(dir / "e" / "f" / "x.bin", false);
    file.write({reinterpret_cast<const std::uint8_t*>("abc"), 3});
    file.commit();
    AtomicPath path(dir / "g" / "y.txt", false);
    write_text(path.temp_path(), "y");
    path.commit();
  }
  EXPECT_EQ(read_text(dir / "g" / "y.txt"), "y");
  EXPECT_EQ(fs::file_size(dir / "e" / "f" / "x.bin"), 3u);
  // A parent that cannot be made (a file is in the way) is named.
  write_text(dir / "plain", "p");
  EXPECT_NE(error_of([&] {
              AtomicFile f(dir / "plain" / "sub" / "x.bin", false);
            }).find("cannot create directory"),
            std::string::npos);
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

TEST(AtomicPath, DirectoryReplacesAnExistingDirectoryWeWroteWhole) {
  TempDir dir;
  fs::create_directories(dir / "d");
  write_text(dir / "d" / "old.txt", "old");
  // Not ours: kept, even with overwrite.
  EXPECT_NE(error_of([&] {
              AtomicPath(dir / "d", true, OutputKind::Directory);
            }).find("a directory funcvol did not write"),
            std::string::npos);
  EXPECT_EQ(read_text(dir / "d" / "old.txt"), "old");
  mark_output_directory(dir / "d");
  AtomicPath out(dir / "d", true, OutputKind::Directory);
  fs::create_directory(out.temp_path());
  mark_output_directory(out.temp_path());
  write_text(out.temp_path() / "new.txt", "new");
  out.commit();
  EXPECT_FALSE(fs::exists(dir / "d" / "old.txt"));
  EXPECT_EQ(read_text(dir / "d" / "new.txt"), "new");
  EXPECT_TRUE(fs::exists(dir / "d" / kOutputMarker));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

// --force replaces a regular file, nothing else: not a device or FIFO (as root, /dev/null became
// a regular file), not a symbolic link, not a directory.
TEST(AtomicPath, OverwriteReplacesOnlyRegularFiles) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  write_text(dir / "real.txt", "keep");
  fs::create_symlink(dir / "real.txt", dir / "link.txt");
  fs::create_directories(dir / "sub");
  const std::pair<const char*, const char*> cases[] = {
      {"fifo", "not a regular file"},
      {"link.txt", "is a symbolic link"},
      {"sub", "is a directory"},
  };
  for (const auto& [name, expected] : cases) {
    SCOPED_TRACE(name);
    EXPECT_NE(error_of([&] { AtomicPath(dir / name, true); }).find(expected), std::string::npos);
    EXPECT_NE(error_of([&] { AtomicFile(dir / name, true); }).find(expected), std::string::npos);
  }
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(dir / "fifo")));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "link.txt")));
  EXPECT_EQ(read_text(dir / "real.txt"), "keep");
  EXPECT_EQ(error_of([&] { check_replaceable("/dev/null", OutputKind::File, true); }),
            "/dev/null: not a regular file (a device, FIFO or socket); --force replaces only "
            "regular files");
}

TEST(AtomicPath, AnInputIsNeverAnOutput) {
  TempDir dir;
  write_text(dir / "in.vti", "x");
  fs::create_directories(dir / "sub");
  const fs::path same = dir / "sub" / ".." / "in.vti";
  EXPECT_NE(error_of([&] {
              refuse_input_as_output(same, {dir / "other", dir / "in.vti"});
            }).find("is also an input"),
            std::string::npos);
  EXPECT_NO_THROW(refuse_input_as_output(dir / "out.fvol", {dir / "in.vti"}));
}

// What a killed run left (its pid is gone) is removed by the next writer to the same target;
// a live process's temporary and unrelated names stay.
TEST(AtomicPath, StaleTemporariesOfDeadRunsAreRemoved) {
  TempDir dir;
  // Above any pid_max Linux allows (2²²): no process has it, and none can be given it meanwhile
  // (a reaped child's pid can be, when a busy test run wraps a pid_max of 32768).
  const std::string dead = "999999999", alive = std::to_string(::getppid());
  write_text(dir / (".a.fvol.tmp." + dead), "stale");
  write_text(dir / (".a.fvol.tmp." + dead + ".2"), "stale");
  write_text(dir / (".a.fvol.tmp." + alive), "live");
  write_text(dir / (".a.fvol.tmp." + dead + "x"), "not ours");
  write_text(dir / (".b.fvol.tmp." + dead), "other target");
  { AtomicFile f(dir / "a.fvol", false); }
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir.path())) left.push_back(e.path().filename());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{".a.fvol.tmp." + alive, ".a.fvol.tmp." + dead + "x",
                                            ".b.fvol.tmp." + dead}));
  // A directory output moved aside by a run killed before the new one took its place is put
  // back, not deleted: it is the user's previous output.
  fs::create_directories(dir / (".out.old." + dead));
  write_text(dir / (".out.old." + dead) / "step.vti", "previous");
  EXPECT_NE(error_of([&] { AtomicPath(dir / "out", false, OutputKind::Directory); }).find("exists"),
            std::string::npos);
  EXPECT_EQ(read_text(dir / "out" / "step.vti"), "previous");
}

TEST(AtomicPath, CommitWithoutWritingIsAnError) {
  TempDir dir;
  AtomicPath file(dir / "a.txt", false);
  EXPECT_NE(error_of([&] { file.commit(); }).find("nothing was written"), std::string::npos);
}

}  // namespace
}  // namespace funcvol::test
