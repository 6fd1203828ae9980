// io/atomic_path: all-or-nothing output. Writers put a file (or a whole directory) at temp_path()
// and commit() moves it onto the target in one rename, so a crash, an exception or a full disk
// never leaves a half-written result where a user or a later run would take it for a good one.
// Must not know what is being written; the temporary lives beside the target (same file system).
#pragma once
#include <filesystem>
#include <vector>

#include "funcvol/io/interrupt_cleanup.h"

namespace funcvol {

// What may be replaced. Only a regular file (never a device, a FIFO, a symbolic link or a
// directory), or a directory that funcvol wrote — one holding kOutputMarker — for directory
// outputs; anything else stays, whatever `overwrite` says. Without `overwrite` nothing is replaced.
enum class OutputKind { File, Directory };
inline constexpr const char* kOutputMarker = ".funcvol-output";
// Throws Error "TARGET: exists; use --force to overwrite", "TARGET: is a directory (…)",
// "TARGET: not a regular file (…)" or "TARGET: a directory funcvol did not write (…)".
void check_replaceable(const std::filesystem::path& target, OutputKind kind, bool overwrite);
// Writes kOutputMarker into `dir` (a directory output under construction).
void mark_output_directory(const std::filesystem::path& dir);
// Throws Error "OUTPUT: is also an input (INPUT); …" when `output` names an existing file that is
// one of `inputs`, or the same path as one of them.
void refuse_input_as_output(const std::filesystem::path& output,
                            const std::vector<std::filesystem::path>& inputs);

// The missing parent directories of an output, created on construction. Unless keep() is called
// (the output was committed), those of them still empty are removed again on destruction: an
// output that did not happen leaves no directory behind, and only what we made, while empty.
class CreatedDirectories {
 public:
  CreatedDirectories() = default;
  // Throws Error "DIR: cannot create directory: …".
  explicit CreatedDirectories(const std::filesystem::path& target);
  CreatedDirectories(CreatedDirectories&& other) noexcept
      : created_(std::move(other.created_)), on_interrupt_(std::move(other.on_interrupt_)) {
    other.created_.clear();
    other.on_interrupt_.clear();
  }
  CreatedDirectories& operator=(CreatedDirectories&& other) noexcept {
    std::swap(created_, other.created_);  // ours goes with `other`, which removes it
    std::swap(on_interrupt_, other.on_interrupt_);
    return *this;
  }
  ~CreatedDirectories();
  void keep() {
    created_.clear();
    on_interrupt_.clear();
  }

 private:
  std::vector<std::filesystem::path> created_;   // outermost first
  std::vector<RemoveOnInterrupt> on_interrupt_;  // the same, removed while empty on a signal
};

class AtomicPath {
 public:
  // Throws as check_replaceable(). Creates the target's missing parent directories (removed again,
  // while empty, when nothing is committed: CreatedDirectories). The temporary is
  // ".NAME.tmp.<pid>" beside target; nothing is created at temp_path() (the writer makes the
  // file or, for OutputKind::Directory, the directory, and marks it with mark_output_directory).
  AtomicPath(std::filesystem::path target, bool overwrite, OutputKind kind = OutputKind::File);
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
  OutputKind kind_ = OutputKind::File;
  CreatedDirectories parents_;
  RemoveOnInterrupt on_interrupt_;  // temp_, until it is renamed into place
  bool committed_ = false;
};

}  // namespace funcvol
