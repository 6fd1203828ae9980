// io/atomic_path: all-or-nothing output. Writers put a file (or a whole directory) at temp_path()
// and commit() moves it onto the target in one rename, so a crash, an exception or a full disk
// never leaves a half-written result where a user or a later run would take it for a good one.
// Must not know what is being written; the temporary lives beside the target (same file system).
#pragma once
#include <filesystem>

namespace funcvol {

class AtomicPath {
 public:
  // Throws Error "TARGET: exists; use --force to overwrite" when target exists and !overwrite.
  // Creates the target's parent directories. The temporary is ".NAME.tmp.<pid>" beside target;
  // nothing is created at temp_path() (the writer makes the file or directory).
  explicit AtomicPath(std::filesystem::path target, bool overwrite);
  AtomicPath(const AtomicPath&) = delete;
  AtomicPath& operator=(const AtomicPath&) = delete;
  // Removes the temporary unless committed.
  ~AtomicPath();

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temp_path() const { return temp_; }
  bool committed() const { return committed_; }

  // Renames temp_path() onto target. A file replaces an existing target atomically; a directory
  // first moves the old target aside, then removes it once the new one is in place.
  // Throws Error when nothing was written at temp_path() or the rename fails.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool overwrite_ = false;
  bool committed_ = false;
};

}  // namespace funcvol
