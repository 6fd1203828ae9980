// viewer/script: `funcvol view --script FILE` — a list of things a user would do, one per line,
// run in order by the viewer (for tests and for recording a session):
//   step T · method raycast|slice · hierarchy bsp|octree|none · samples N · cache on|off|N
//   tf PRESET|FILE.json · range LO HI|auto · azimuth DEG · elevation DEG · distance D
//   orbit DX DY · pan DX DY · zoom NOTCHES · drag FRAMES DX DY · reset · play · pause · loop on|off
//   · speed S adaptive on|off · wait SECONDS · status · screenshot FILE.png · window-shot FILE.png
//   panels on|off|all · save-tf FILE.json · quit
// (screenshot: the volume alone at the render size; window-shot: the window with its panels.)
// Blank lines and lines starting with # are skipped. The whole file is checked before the viewer
// opens its window, so a mistake is one line "FILE:LINE: problem" and no window. No window here.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace funcvol::viewer {

struct ScriptCommand {
  int line = 0;
  std::string verb;
  std::vector<std::string> words;  // the arguments as written
  std::vector<double> numbers;     // the arguments parsed, for the verbs that take numbers
};

// `steps`: the sequence's step count, so that `step T` out of range is refused here.
std::vector<ScriptCommand> parse_script(const std::filesystem::path& file, std::size_t steps);
// The same for text already in memory; `name` stands for the file in messages.
std::vector<ScriptCommand> parse_script_text(const std::string& text, const std::string& name,
                                             std::size_t steps);

// Hands out the commands in order; `wait S` holds the rest back for S seconds of frames, so
// playback and interaction run in between (and fps can be measured).
class ScriptRunner {
 public:
  ScriptRunner() = default;
  explicit ScriptRunner(std::vector<ScriptCommand> commands) : commands_(std::move(commands)) {}
  // The next command to run at time `now`, or nullptr while waiting or when done.
  const ScriptCommand* next(double now);
  void wait_until(double time) { resume_at_ = time; }
  bool done() const { return position_ >= commands_.size(); }
  bool active() const { return !commands_.empty(); }

 private:
  std::vector<ScriptCommand> commands_;
  std::size_t position_ = 0;
  double resume_at_ = -1e300;
};

}  // namespace funcvol::viewer
