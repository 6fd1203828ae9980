// io/atomic_file: writes a file so that anyone looking at the target path sees either what was
// there before or the complete new file — never a partial one. Bytes go to a temporary beside the
// target (same directory, so the final rename cannot cross file systems); commit() flushes,
// fsyncs and renames it into place; destruction without commit() removes the temporary. It knows
// nothing of what is written; it must not leave temporaries behind or replace a file the caller
// asked to keep.
#pragma once
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>

#include "funcvol/io/atomic_path.h"
#include "funcvol/io/interrupt_cleanup.h"

namespace funcvol {

class AtomicFile {
 public:
  // Creates `.NAME.tmp.<pid>` beside `target` (and the target's missing parent directories,
  // removed again while empty when nothing is committed). Throws Error("NAME: exists; use --force
  // to overwrite") when the target exists and `overwrite` is false, or when the temporary cannot be
  // created.
  AtomicFile(std::filesystem::path target, bool overwrite);
  ~AtomicFile();
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Appends; throws Error naming the target on a short write (disk full). After a failed write
  // the file is poisoned: later writes and commit() throw too.
  void write(std::span<const std::uint8_t> bytes);
  std::uint64_t size() const { return size_; }

  // Makes the file durable and visible under the target name. Throws Error on failure (the
  // temporary is then still removed by the destructor); calling it twice is a logic error.
  void commit();

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary() const { return temporary_; }
  bool committed() const { return committed_; }

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  [[noreturn]] void fail(const std::string& problem);
  void place();

  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::unique_ptr<std::FILE, Closer> file_;
  CreatedDirectories parents_;
  RemoveOnInterrupt on_interrupt_;  // the temporary, until it is renamed into place
  std::uint64_t size_ = 0;
  bool overwrite_ = false;
  bool failed_ = false;
  bool committed_ = false;
};

}  // namespace funcvol
