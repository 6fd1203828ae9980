#include "funcvol/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

#include "funcvol/core/error.h"
#include "funcvol/io/atomic_path.h"

namespace funcvol {
namespace fs = std::filesystem;

namespace {

std::string errno_text() { return std::strerror(errno); }

// symlink_status, not status: a dangling symlink at the target is still something the user has
// there, and must not be replaced silently.
bool something_at(const fs::path& p) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(p, ec));
}

// After a rename the new directory entry is only durable once the directory itself is synced.
// Best effort: some file systems refuse fsync on a directory, and the data is already safe.
void sync_directory(const fs::path& dir) {
  int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace

AtomicFile::AtomicFile(fs::path target, bool overwrite)
    : target_(std::move(target)), overwrite_(overwrite) {
  if (!target_.has_filename()) throw Error(target_.string() + ": not a file name");
  remove_stale_temporaries(target_);  // first: it may put back an output a killed run moved aside
  check_replaceable(target_, OutputKind::File, overwrite_);
  parents_ = CreatedDirectories(target_);

  // "x" (C11 exclusive create) so that we never truncate someone else's temporary, e.g. a second
  // writer to the same target in this process; a counter then makes the name unique.
  // Appended piece by piece: GCC 12 gives a false -Wrestrict for `"." + std::string&&`.
  std::string base(1, '.');
  base += target_.filename().string();
  base += ".tmp.";
  base += std::to_string(::getpid());
  int open_errno = 0;  // fopen's, kept past the registry's lock
  for (int attempt = 0; attempt < 1000 && !file_; ++attempt) {
    temporary_ =
        target_.parent_path() / (attempt == 0 ? base : base + "." + std::to_string(attempt));
    on_interrupt_ = RemoveOnInterrupt::created_by(temporary_, [&] {
      file_.reset(std::fopen(temporary_.c_str(), "wbx"));
      open_errno = errno;
      return file_ != nullptr;
    });
    if (!file_ && open_errno != EEXIST) break;
  }
  if (!file_) {
    errno = open_errno;
    std::string why = errno_text();
    temporary_.clear();  // not ours: the destructor must not remove it
    throw Error(target_.string() + ": cannot create a temporary file beside it: " + why);
  }
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : target_(std::move(other.target_)),
      temporary_(std::move(other.temporary_)),
      file_(std::move(other.file_)),
      parents_(std::move(other.parents_)),
      on_interrupt_(std::move(other.on_interrupt_)),
      size_(other.size_),
      overwrite_(other.overwrite_),
      failed_(other.failed_),
      committed_(other.committed_) {
  other.temporary_.clear();
  other.committed_ = true;  // the moved-from object owns nothing to clean up
}

AtomicFile::~AtomicFile() {
  file_.reset();
  if (!committed_ && !temporary_.empty()) {
    std::error_code ec;  // nothing useful to do on failure inside a destructor
    fs::remove(temporary_, ec);
  }
}

void AtomicFile::fail(const std::string& problem) {
  failed_ = true;
  throw Error(target_.string() + ": " + problem);
}

void AtomicFile::write(std::span<const std::uint8_t> bytes) {
  if (committed_ || !file_) throw std::logic_error("AtomicFile::write after commit");
  if (failed_) fail("cannot write: an earlier write failed");
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_.get()) != bytes.size())
    fail("write failed: " + errno_text());
  size_ += bytes.size();
}

void AtomicFile::commit() {
  if (committed_ || !file_) throw std::logic_error("AtomicFile::commit called twice");
  if (failed_) fail("cannot finish: an earlier write failed");
  // fsync before rename: otherwise a crash can leave the new name pointing at a file whose data
  // never reached the disk, which is exactly the partial output this class exists to prevent.
  if (std::fflush(file_.get()) != 0) fail("write failed: " + errno_text());
  if (::fsync(::fileno(file_.get())) != 0) fail("fsync failed: " + errno_text());
  if (std::fclose(file_.release()) != 0) fail("close failed: " + errno_text());
  place();
  committed_ = true;
  parents_.keep();
  on_interrupt_.release();
  sync_directory(target_.parent_path());
}

void AtomicFile::place() {
  if (overwrite_) {
    check_replaceable(target_, OutputKind::File, true);  // it may have changed since we looked
    if (std::rename(temporary_.c_str(), target_.c_str()) != 0)
      fail("cannot rename " + temporary_.string() + " to it: " + errno_text());
    return;
  }
  // Without --force the target may have appeared since the constructor looked. link() fails with
  // EEXIST atomically, where check-then-rename would race and replace it.
  if (::link(temporary_.c_str(), target_.c_str()) == 0) {
    ::unlink(temporary_.c_str());
    return;
  }
  if (errno == EEXIST) fail("exists; use --force to overwrite");
  // File systems without hard links (FAT, some network mounts): the best remaining is to look
  // once more and rename.
  if (something_at(target_)) fail("exists; use --force to overwrite");
  if (std::rename(temporary_.c_str(), target_.c_str()) != 0)
    fail("cannot rename " + temporary_.string() + " to it: " + errno_text());
}

}  // namespace funcvol
