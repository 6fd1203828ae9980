// io/interrupt_cleanup: a signal that arrives between a temporary's creation and its registration
// still finds it registered. Each case runs in a child process (a death test: the watcher ends
// the process with the signal; forked, so that it sees the parent's paths), which makes the path
// and a marker that is not registered, raises SIGINT and then waits 50 ms before created_by
// registers the path — long enough for the watcher to act first if it did not wait for the
// registry's lock. The parent then looks at what the child left: the marker, not the path.
#include "funcvol/io/interrupt_cleanup.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "io_test_support.h"

namespace funcvol::test {
namespace {

// In the child: install the watcher, write the marker "made" beside `path` and create `path` with
// `make`, interrupt the process inside created_by's `create`, and sleep until the watcher ends it.
[[noreturn]] void interrupted_while_creating(const fs::path& path, RemoveOnInterrupt::Removal how,
                                             const std::function<void()>& make) {
  install_interrupt_cleanup();
  RemoveOnInterrupt held = RemoveOnInterrupt::created_by(
      path,
      [&] {
        std::ofstream(path.parent_path() / "made") << "the child ran";
        make();
        ::kill(::getpid(), SIGINT);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        return true;
      },
      how);
  for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
}

TEST(InterruptCleanupDeathTest, ASignalWhileATemporaryIsCreatedRemovesIt) {
  TempDir dir;
  const fs::path temporary = dir / ".out.fvol.tmp.1";
  EXPECT_EXIT(interrupted_while_creating(temporary, RemoveOnInterrupt::Removal::Tree,
                                         [&] { std::ofstream(temporary) << "partial"; }),
              testing::KilledBySignal(SIGINT), "");
  EXPECT_TRUE(fs::exists(dir / "made"));
  EXPECT_FALSE(fs::exists(temporary));
}

TEST(InterruptCleanupDeathTest, ASignalWhileAnOutputDirectoryIsCreatedRemovesItWhenEmpty) {
  TempDir dir;
  const fs::path created = dir / "frames";
  EXPECT_EXIT(interrupted_while_creating(created, RemoveOnInterrupt::Removal::IfEmpty,
                                         [&] { fs::create_directory(created); }),
              testing::KilledBySignal(SIGINT), "");
  EXPECT_TRUE(fs::exists(dir / "made"));  // and only what was registered is gone
  EXPECT_FALSE(fs::exists(created));
}

}  // namespace
}  // namespace funcvol::test
