#include "funcvol/io/interrupt_cleanup.h"

#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace funcvol {
namespace fs = std::filesystem;

namespace {

struct Registry {
  std::mutex mutex;
  std::multiset<fs::path> paths;
  std::multiset<fs::path> empty_dirs;  // removed only when empty, innermost first
};

// Never destroyed: a signal during exit() must still find it.
Registry& registry() {
  static Registry* r = new Registry;
  return *r;
}

sigset_t interrupt_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

// Runs in ordinary thread context (sigwait, not a handler), so it may take locks and use
// std::filesystem. The registry's lock is kept: no writer registers anything new meanwhile.
[[noreturn]] void watch() {
  const sigset_t set = interrupt_signals();
  int signal_number = 0;
  while (sigwait(&set, &signal_number) != 0) {
  }
  Registry& r = registry();
  r.mutex.lock();
  for (const fs::path& p : r.paths) {
    std::error_code ignored;
    fs::remove_all(p, ignored);
  }
  std::vector<fs::path> dirs(r.empty_dirs.begin(), r.empty_dirs.end());
  std::sort(dirs.begin(), dirs.end(), [](const fs::path& a, const fs::path& b) {
    return a.string().size() > b.string().size();  // a child's path is longer than its parent's
  });
  for (const fs::path& d : dirs) {
    std::error_code ignored;
    if (fs::is_directory(d, ignored) && fs::is_empty(d, ignored)) fs::remove(d, ignored);
  }
  // End the process as the signal would have: default action, delivered to this thread.
  ::signal(signal_number, SIG_DFL);
  sigset_t one;
  sigemptyset(&one);
  sigaddset(&one, signal_number);
  pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
  ::raise(signal_number);
  ::_exit(128 + signal_number);
}

bool process_alive(long pid) {
  if (pid <= 0) return false;
  return ::kill(pid_t(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

void install_interrupt_cleanup() {
  const sigset_t set = interrupt_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread(watch).detach();
}

RemoveOnInterrupt::RemoveOnInterrupt(fs::path path, Removal how)
    : path_(std::move(path)), how_(how) {
  if (path_.empty()) return;
  std::lock_guard lock(registry().mutex);
  (how_ == Removal::Tree ? registry().paths : registry().empty_dirs).insert(path_);
}

RemoveOnInterrupt RemoveOnInterrupt::created_by(fs::path path, const std::function<bool()>& create,
                                                Removal how) {
  RemoveOnInterrupt out;
  std::lock_guard lock(registry().mutex);
  if (!create() || path.empty()) return out;
  (how == Removal::Tree ? registry().paths : registry().empty_dirs).insert(path);
  out.path_ = std::move(path);
  out.how_ = how;
  return out;
}

RemoveOnInterrupt::~RemoveOnInterrupt() { release(); }

RemoveOnInterrupt::RemoveOnInterrupt(RemoveOnInterrupt&& other) noexcept
    : path_(std::move(other.path_)), how_(other.how_) {
  other.path_.clear();
}

RemoveOnInterrupt& RemoveOnInterrupt::operator=(RemoveOnInterrupt&& other) noexcept {
  if (this != &other) {
    release();
    path_ = std::move(other.path_);
    how_ = other.how_;
    other.path_.clear();
  }
  return *this;
}

void RemoveOnInterrupt::release() {
  if (path_.empty()) return;
  std::lock_guard lock(registry().mutex);
  auto& paths = how_ == Removal::Tree ? registry().paths : registry().empty_dirs;
  if (auto it = paths.find(path_); it != paths.end()) paths.erase(it);
  path_.clear();
}

void remove_stale_temporaries(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string name = target.filename().string();
  if (name.empty()) return;
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) return;
  const std::string prefixes[] = {"." + name + ".tmp.", "." + name + ".old."};
  for (const fs::directory_entry& entry : it) {
    const std::string entry_name = entry.path().filename().string();
    for (const std::string& prefix : prefixes) {
      if (entry_name.rfind(prefix, 0) != 0) continue;
      // PID, optionally ".N" (AtomicFile's counter); nothing else.
      const std::string rest = entry_name.substr(prefix.size());
      std::size_t digits = 0;
      while (digits < rest.size() && std::isdigit(static_cast<unsigned char>(rest[digits])))
        ++digits;
      if (digits == 0 || digits > 9) continue;
      std::size_t end = digits;
      if (end < rest.size() && rest[end] == '.') {
        std::size_t more = end + 1;
        while (more < rest.size() && std::isdigit(static_cast<unsigned char>(rest[more]))) ++more;
        if (more == end + 1) continue;
        end = more;
      }
      if (end != rest.size()) continue;
      const long pid = std::stol(rest.substr(0, digits));
      if (pid == long(::getpid()) || process_alive(pid)) continue;
      struct stat st {};
      if (::lstat(entry.path().c_str(), &st) != 0 || st.st_uid != ::getuid()) continue;
      // A directory output moved aside (".old") by a run that died before the new one took its
      // place is the user's previous output: put it back, do not delete it.
      if (prefix == prefixes[1] && !fs::exists(fs::symlink_status(target, ec))) {
        fs::rename(entry.path(), target, ec);
        continue;
      }
      fs::remove_all(entry.path(), ec);
    }
  }
}

}  // namespace funcvol
