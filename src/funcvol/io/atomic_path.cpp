#include "funcvol/io/atomic_path.h"

#include <unistd.h>

#include <string>
#include <system_error>

#include "funcvol/core/error.h"

namespace funcvol {
namespace fs = std::filesystem;

namespace {

fs::path sibling(const fs::path& target, const std::string& tag) {
  std::string name(1, '.');
  name.append(target.filename().string()).append(1, '.').append(tag).append(1, '.');
  name.append(std::to_string(::getpid()));
  return target.parent_path() / name;
}

void remove_quietly(const fs::path& path) {
  std::error_code ignored;
  fs::remove_all(path, ignored);
}

}  // namespace

AtomicPath::AtomicPath(fs::path target, bool overwrite)
    : target_(std::move(target)), overwrite_(overwrite) {
  if (target_.empty()) throw Error("output path is empty");
  if (!target_.has_filename()) target_ = target_.parent_path();  // "dir/" names "dir"
  std::error_code ec;
  if (fs::exists(fs::symlink_status(target_, ec)) && !overwrite)
    throw Error(target_.string() + ": exists; use --force to overwrite");
  const fs::path parent = target_.parent_path();
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec) throw Error(parent.string() + ": cannot create directory: " + ec.message());
  }
  temp_ = sibling(target_, "tmp");
  remove_quietly(temp_);  // a leftover of an earlier crash of a process with our pid
}

AtomicPath::~AtomicPath() {
  if (!committed_) remove_quietly(temp_);
}

void AtomicPath::commit() {
  if (committed_) return;
  std::error_code ec;
  const fs::file_status written = fs::symlink_status(temp_, ec);
  if (!fs::exists(written))
    throw Error(target_.string() + ": nothing was written (missing " + temp_.string() + ")");
  if (fs::exists(fs::symlink_status(target_, ec)) && !overwrite_)
    throw Error(target_.string() + ": exists; use --force to overwrite");

  if (fs::is_directory(written) && fs::exists(target_, ec)) {
    // rename(2) cannot replace a non-empty directory: move the old one aside first.
    const fs::path old = sibling(target_, "old");
    remove_quietly(old);
    fs::rename(target_, old, ec);
    if (ec) throw Error(target_.string() + ": cannot replace: " + ec.message());
    fs::rename(temp_, target_, ec);
    if (ec) {
      std::error_code restore;
      fs::rename(old, target_, restore);
      throw Error(target_.string() + ": cannot rename " + temp_.string() + ": " + ec.message());
    }
    remove_quietly(old);
  } else {
    fs::rename(temp_, target_, ec);
    if (ec)
      throw Error(target_.string() + ": cannot rename " + temp_.string() + ": " + ec.message());
  }
  committed_ = true;
}

}  // namespace funcvol
