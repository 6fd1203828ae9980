#include "funcvol/io/atomic_path.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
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

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::equivalent(a, b, ec)) return true;
  const fs::path ca = fs::weakly_canonical(a, ec);
  if (ec) return false;
  const fs::path cb = fs::weakly_canonical(b, ec);
  return !ec && ca == cb;
}

}  // namespace

void check_replaceable(const fs::path& target, OutputKind kind, bool overwrite) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (!fs::exists(st)) return;
  const std::string name = target.string();
  if (!overwrite) throw Error(name + ": exists; use --force to overwrite");
  if (fs::is_symlink(st))
    throw Error(name + ": is a symbolic link; --force replaces only regular files");
  if (kind == OutputKind::File) {
    if (fs::is_directory(st))
      throw Error(name + ": is a directory; --force replaces only regular files");
    if (!fs::is_regular_file(st))
      throw Error(name +
                  ": not a regular file (a device, FIFO or socket); --force replaces only "
                  "regular files");
    return;
  }
  if (!fs::is_directory(st))
    throw Error(name +
                ": exists and is not a directory; --force replaces only a directory "
                "funcvol wrote");
  if (!fs::is_regular_file(fs::symlink_status(target / kOutputMarker, ec)))
    throw Error(name + ": a directory funcvol did not write (no " + kOutputMarker +
                " in it); --force will not replace it: remove it yourself or choose another name");
}

void mark_output_directory(const fs::path& dir) {
  const fs::path marker = dir / kOutputMarker;
  std::FILE* f = std::fopen(marker.c_str(), "wx");
  if (!f) throw Error(marker.string() + ": cannot create: " + std::strerror(errno));
  std::fputs("Written by funcvol; `funcvol ... --force` may replace this directory as a whole.\n",
             f);
  if (std::fclose(f) != 0) throw Error(marker.string() + ": write failed");
}

void refuse_input_as_output(const fs::path& output, const std::vector<fs::path>& inputs) {
  for (const fs::path& in : inputs)
    if (!in.empty() && same_file(output, in))
      throw Error(output.string() + ": is also an input (" + in.string() +
                  "); refusing to overwrite it — choose another output name");
}

namespace {

// Removes the directories of `dirs` that are empty, innermost first.
void remove_empty(const std::vector<fs::path>& dirs) {
  std::error_code ec;  // nothing useful to do on failure while cleaning up
  for (auto it = dirs.rbegin(); it != dirs.rend(); ++it)
    if (fs::is_directory(*it, ec) && fs::is_empty(*it, ec)) fs::remove(*it, ec);
}

}  // namespace

CreatedDirectories::CreatedDirectories(const fs::path& target) {
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path dir = target.parent_path(); !dir.empty() && !fs::exists(dir, ec);
       dir = dir.parent_path()) {
    missing.push_back(dir);
    if (dir == dir.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    bool made = false;
    RemoveOnInterrupt registered = RemoveOnInterrupt::created_by(
        *it, [&] { return made = fs::create_directory(*it, ec); },
        RemoveOnInterrupt::Removal::IfEmpty);
    if (ec) {
      const std::string problem = it->string() + ": cannot create directory: " + ec.message();
      on_interrupt_.clear();
      remove_empty(created_);  // the ones made so far
      created_.clear();
      throw Error(problem);
    }
    if (!made) continue;  // someone else made it meanwhile: not ours to remove
    created_.push_back(*it);
    on_interrupt_.push_back(std::move(registered));
  }
}

CreatedDirectories::~CreatedDirectories() {
  on_interrupt_.clear();
  remove_empty(created_);
}

AtomicPath::AtomicPath(fs::path target, bool overwrite, OutputKind kind)
    : target_(std::move(target)), overwrite_(overwrite), kind_(kind) {
  if (target_.empty()) throw Error("output path is empty");
  if (!target_.has_filename()) target_ = target_.parent_path();  // "dir/" names "dir"
  std::error_code ec;
  remove_stale_temporaries(target_);  // first: it may put back an output a killed run moved aside
  check_replaceable(target_, kind_, overwrite_);
  parents_ = CreatedDirectories(target_);
  temp_ = sibling(target_, "tmp");
  remove_quietly(temp_);  // a leftover of an earlier crash of a process with our pid
  on_interrupt_ = RemoveOnInterrupt(temp_);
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
  // Again: the target may have changed since the constructor looked.
  check_replaceable(target_, kind_, overwrite_);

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
  parents_.keep();
  on_interrupt_.release();
}

}  // namespace funcvol
