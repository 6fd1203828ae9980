// io/interrupt_cleanup: what an interrupted run leaves behind. Writers register the temporaries
// they create (AtomicFile, AtomicPath) and, for a run of outputs that is all or nothing (render
// --steps), the outputs written so far; when SIGINT, SIGTERM or SIGHUP ends the process, a watcher
// thread removes every registered path and then lets the signal end the process as it would have.
// The registry is process-wide by necessity (a signal is); without install_interrupt_cleanup()
// registration does nothing but keep a set of names.
// Stale temporaries of a run that was killed outright (SIGKILL, a power cut) are removed by the
// next writer to the same target: remove_stale_temporaries().
#pragma once
#include <filesystem>
#include <functional>

namespace funcvol {

// Blocks SIGINT, SIGTERM and SIGHUP in the calling thread (and so in every thread it starts
// afterwards) and starts the watcher. Call once, first thing in main, before any thread exists.
void install_interrupt_cleanup();

// Registers `path` (a file or a directory tree) for removal on interrupt while alive.
class RemoveOnInterrupt {
 public:
  // Tree: the path and all below it (a temporary); IfEmpty: a directory we created for an
  // output, removed only when empty, after every Tree path is gone.
  enum class Removal { Tree, IfEmpty };
  RemoveOnInterrupt() = default;
  explicit RemoveOnInterrupt(std::filesystem::path path, Removal how = Removal::Tree);
  ~RemoveOnInterrupt();
  RemoveOnInterrupt(RemoveOnInterrupt&& other) noexcept;
  RemoveOnInterrupt& operator=(RemoveOnInterrupt&& other) noexcept;
  RemoveOnInterrupt(const RemoveOnInterrupt&) = delete;
  RemoveOnInterrupt& operator=(const RemoveOnInterrupt&) = delete;
  // Keeps the path (it is complete now); the registration ends.
  void release();
  // Runs `create` (true: it made `path`, which is then ours) and registers the path in one step,
  // under the registry's lock: an interrupt between creating and registering would leave the
  // path behind (the watcher waits for the lock). Nothing is registered when `create` fails;
  // `create` must not register anything itself.
  static RemoveOnInterrupt created_by(std::filesystem::path path,
                                      const std::function<bool()>& create,
                                      Removal how = Removal::Tree);

 private:
  std::filesystem::path path_;
  Removal how_ = Removal::Tree;
};

// Removes ".NAME.tmp.PID[.N]" and ".NAME.old.PID" beside `target` that belong to this user and
// whose PID is no running process: what a killed run of ours left. Best effort, never throws.
void remove_stale_temporaries(const std::filesystem::path& target);

}  // namespace funcvol
