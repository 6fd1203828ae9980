#include "script.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "funcvol/core/error.h"

namespace funcvol::viewer {

namespace {

// How each verb's arguments look: a fixed count of numbers, or words from a list.
struct Shape {
  int numbers = 0;                   // arguments that must be numbers
  std::vector<std::string> choices;  // one word of these (when non-empty)
  bool path = false;                 // one free word (a file or a preset name)
  bool number_or_choice = false;     // one number or one of `choices`
};

Shape numbers(int n) {
  Shape s;
  s.numbers = n;
  return s;
}
Shape choice(std::vector<std::string> words) {
  Shape s;
  s.choices = std::move(words);
  return s;
}
Shape number_or(int n, std::vector<std::string> words) {
  Shape s = choice(std::move(words));
  s.numbers = n;
  s.number_or_choice = true;
  return s;
}
Shape path() {
  Shape s;
  s.path = true;
  return s;
}

const std::map<std::string, Shape>& shapes() {
  static const std::map<std::string, Shape> s = {
      {"step", numbers(1)},
      {"method", choice({"raycast", "slice"})},
      {"hierarchy", choice({"bsp", "octree", "none"})},
      {"samples", numbers(1)},
      {"cache", number_or(1, {"on", "off"})},
      {"tf", path()},
      {"range", number_or(2, {"auto"})},
      {"azimuth", numbers(1)},
      {"elevation", numbers(1)},
      {"distance", numbers(1)},
      {"orbit", numbers(2)},
      {"pan", numbers(2)},
      {"zoom", numbers(1)},
      {"drag", numbers(3)},
      {"reset", {}},
      {"play", {}},
      {"pause", {}},
      {"loop", choice({"on", "off"})},
      {"speed", numbers(1)},
      {"adaptive", choice({"on", "off"})},
      {"wait", numbers(1)},
      {"status", {}},
      {"screenshot", path()},
      {"window-shot", path()},
      {"panels", choice({"on", "off", "all"})},
      {"save-tf", path()},
      {"quit", {}},
  };
  return s;
}

std::string verbs() {
  std::string v;
  for (const auto& [name, shape] : shapes()) v += (v.empty() ? "" : ", ") + name;
  return v;
}

bool parse_number(const std::string& word, double& x) {
  const char* end = word.data() + word.size();
  const auto r = std::from_chars(word.data(), end, x);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(x);
}

void check_values(const ScriptCommand& c, std::size_t steps, const std::string& where) {
  auto fail = [&](const std::string& problem) {
    throw Error(where + ": " + c.verb + ": " + problem);
  };
  if (c.numbers.empty()) return;
  const double x = c.numbers[0];
  const bool integer = x == std::floor(x);
  if (c.verb == "step" && (!integer || x < 0 || x >= double(steps)))
    fail("step " + c.words[0] + " is not one of the file's steps 0.." + std::to_string(steps - 1));
  if (c.verb == "samples" && (!integer || x < 1 || x > 65536)) fail("expected 1..65536");
  if (c.verb == "cache" && (!integer || x < 2 || x > 1024))
    fail("expected on, off or a grid size 2..1024");
  if (c.verb == "speed" && !(x > 0 && x <= 1000)) fail("expected steps per second in (0, 1000]");
  if (c.verb == "wait" && !(x >= 0 && x <= 3600)) fail("expected seconds in [0, 3600]");
  if (c.verb == "distance" && !(x > 0)) fail("expected a distance > 0");
  if (c.verb == "elevation" && !(std::abs(x) < 90)) fail("expected degrees in (-90, 90)");
  if (c.verb == "range" && !(c.numbers[1] > c.numbers[0])) fail("LO must be below HI");
  if (c.verb == "drag" && (!integer || x < 1 || x > 100000))
    fail("expected FRAMES DX DY, FRAMES ≥ 1");
}

}  // namespace

std::vector<ScriptCommand> parse_script_text(const std::string& text, const std::string& name,
                                             std::size_t steps) {
  std::vector<ScriptCommand> commands;
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream words(line);
    ScriptCommand c;
    c.line = number;
    if (!(words >> c.verb) || c.verb.front() == '#') continue;
    for (std::string w; words >> w;) c.words.push_back(w);
    const std::string where = name + ":" + std::to_string(number);
    const auto it = shapes().find(c.verb);
    if (it == shapes().end())
      throw Error(where + ": unknown command '" + c.verb + "' (commands: " + verbs() + ")");
    const Shape& shape = it->second;
    std::string expected;
    bool ok = false;
    if (shape.number_or_choice && c.words.size() == 1 && !shape.choices.empty() &&
        std::find(shape.choices.begin(), shape.choices.end(), c.words[0]) != shape.choices.end()) {
      ok = true;
    } else if (shape.numbers > 0) {
      ok = c.words.size() == std::size_t(shape.numbers);
      for (const std::string& w : c.words) {
        double x = 0;
        ok = ok && parse_number(w, x);
        c.numbers.push_back(x);
      }
      expected = std::to_string(shape.numbers) + " number" + (shape.numbers > 1 ? "s" : "");
      if (shape.number_or_choice) expected += " or " + shape.choices.front();
      if (!ok) c.numbers.clear();
    } else if (!shape.choices.empty()) {
      ok = c.words.size() == 1 &&
           std::find(shape.choices.begin(), shape.choices.end(), c.words[0]) != shape.choices.end();
      for (const std::string& choice : shape.choices)
        expected += (expected.empty() ? "" : " or ") + choice;
    } else if (shape.path) {
      ok = c.words.size() == 1;
      expected = "one file name or preset (no spaces)";
    } else {
      ok = c.words.empty();
      expected = "no arguments";
    }
    if (!ok) throw Error(where + ": " + c.verb + ": expected " + expected);
    check_values(c, steps, where);
    commands.push_back(std::move(c));
  }
  return commands;
}

std::vector<ScriptCommand> parse_script(const std::filesystem::path& file, std::size_t steps) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string() + ": cannot open the script");
  std::stringstream text;
  text << in.rdbuf();
  return parse_script_text(text.str(), file.string(), steps);
}

const ScriptCommand* ScriptRunner::next(double now) {
  if (now < resume_at_ || done()) return nullptr;
  return &commands_[position_++];
}

}  // namespace funcvol::viewer
