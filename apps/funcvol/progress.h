// A progress line on stderr when stderr is a terminal ("encode [#####     ] 12/100 3.2 s");
// silent otherwise, so logs and pipes stay clean.
#pragma once
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <string>

namespace funcvol::cli {

class Progress {
 public:
  Progress(std::string label, std::size_t total)
      : label_(std::move(label)),
        total_(total),
        active_(isatty(2) && total > 1),
        start_(std::chrono::steady_clock::now()) {}
  ~Progress() { done(); }
  void update(std::size_t completed, const std::string& note = {}) {
    if (!active_) return;
    const int width = 30;
    const int filled = total_ ? int(width * completed / total_) : width;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\r%s [%s%s] %zu/%zu %.1f s %s\033[K", label_.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(),
                 completed, total_, s, note.c_str());
    std::fflush(stderr);
  }
  // Erases the progress line so that a line printed next (a table row on stdout, when both go
  // to the terminal) starts at the margin; the next update() draws it again below.
  void clear() {
    if (!active_) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
  void done() {
    if (active_) std::fprintf(stderr, "\r\033[K");
    active_ = false;
  }

 private:
  std::string label_;
  std::size_t total_;
  bool active_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace funcvol::cli
