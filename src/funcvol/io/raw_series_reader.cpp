// Reads the raw series format described in io/raw_series.h. series.json and every file size are
// checked when the series is opened; values are read one step at a time.
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "funcvol/core/error.h"
#include "funcvol/core/size_limits.h"
#include "funcvol/io/float32_file.h"
#include "funcvol/io/raw_series.h"
#include "funcvol/io/series_sources.h"

namespace funcvol {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct RawStep {
  double time = 0;
  std::string values_file;
  std::string points_file;  // "" = the series' points
};

// Access to series.json members with messages that name the file and the member.
class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& problem) const { throw Error(file_ + ": " + problem); }
  const json& member(const json& object, const char* key, const std::string& where) const {
    if (!object.is_object() || !object.contains(key)) fail(where + "missing \"" + key + "\"");
    return object[key];
  }
  std::string string(const json& object, const char* key, const std::string& where = "") const {
    const json& v = member(object, key, where);
    if (!v.is_string() || v.get<std::string>().empty())
      fail(where + "\"" + key + "\" must be a non-empty string");
    return v.get<std::string>();
  }
  double number(const json& v, const std::string& what) const {
    if (!v.is_number() || !std::isfinite(v.get<double>())) fail(what + " must be a finite number");
    return v.get<double>();
  }
  Vec3 vec3(const json& object, const char* key) const {
    const json& v = member(object, key, "grid: ");
    if (!v.is_array() || v.size() != 3)
      fail(std::string("grid: \"") + key + "\" must be 3 numbers");
    return {number(v[0], key), number(v[1], key), number(v[2], key)};
  }

 private:
  std::string file_;
};

class RawSeries final : public Series {
 public:
  RawSeries(const fs::path& json_file, const FieldSpec& field) : json_file_(json_file) {
    dir_ = json_file.parent_path();
    parse(json_file);
    if (!field.name.empty() && field.name != field_)
      throw Error(json_file.string() + ": field '" + field.name +
                  "' not found; available: " + field_);
    magnitude_ = field.magnitude;
    if (points_file_.empty() && !grid_)
      for (std::size_t i = 0; i < steps_.size(); ++i)
        if (steps_[i].points_file.empty())
          throw Error(json_file.string() + ": step " + std::to_string(i) +
                      " has no \"points\" and the series has neither \"points\" nor \"grid\"");
    // Every file, checked up front: a series that opens reads to the end.
    if (!points_file_.empty()) check_float32_file(dir_ / points_file_, 3 * count_);
    for (const RawStep& s : steps_) {
      check_float32_file(dir_ / s.values_file, count_);
      if (!s.points_file.empty()) check_float32_file(dir_ / s.points_file, 3 * count_);
    }
  }

  std::size_t step_count() const override { return steps_.size(); }
  std::vector<std::string> input_files() const override {
    std::vector<std::string> files{json_file_.string()};
    if (!points_file_.empty()) files.push_back((dir_ / points_file_).string());
    for (const RawStep& s : steps_) {
      files.push_back((dir_ / s.values_file).string());
      if (!s.points_file.empty()) files.push_back((dir_ / s.points_file).string());
    }
    return files;
  }
  std::string field_name() const override { return field_ + (magnitude_ ? ":magnitude" : ""); }
  std::string description() const override {
    return "raw series " + json_file_.string() + " (" + step_count_text(steps_.size()) +
           "), field " + field_ + (magnitude_ ? ":magnitude" : "");
  }

  Samples read_step(std::size_t i) override {
    if (i >= steps_.size())
      throw Error(json_file_.string() + ": step " + std::to_string(i) + " out of range (" +
                  std::to_string(steps_.size()) + " steps)");
    const RawStep& step = steps_[i];
    Samples samples;
    samples.points = step.points_file.empty() ? series_points() : step_points(step.points_file);
    const fs::path values_file = dir_ / step.values_file;
    samples.values = read_float32_file(values_file, count_);
    if (magnitude_)
      for (float& v : samples.values) v = std::abs(v);
    samples.time = step.time;
    samples.source = values_file.string();
    samples.validate();
    return samples;
  }

 private:
  void parse(const fs::path& file) {
    json root;
    {
      std::ifstream in(file);
      if (!in) throw Error(file.string() + ": no such file");
      try {
        root = json::parse(in);
      } catch (const json::exception& e) {
        throw Error(file.string() + ": invalid JSON: " + e.what());
      }
    }
    const JsonReader r(file.string());
    if (!root.is_object()) r.fail("not a JSON object");
    if (r.string(root, "format") != kRawSeriesFormat)
      r.fail(std::string("\"format\" is not \"") + kRawSeriesFormat + "\"");
    const json& version = r.member(root, "version", "");
    if (!version.is_number_integer()) r.fail("\"version\" must be an integer");
    if (version.get<int>() != kRawSeriesVersion)
      r.fail("version " + std::to_string(version.get<int>()) +
             " is not supported (this funcvol reads " + std::to_string(kRawSeriesVersion) + ")");
    const json& count = r.member(root, "count", "");
    if (!count.is_number_unsigned() || count.get<std::uint64_t>() == 0)
      r.fail("\"count\" must be a positive integer");
    // 2⁵⁸ points need 2⁶² bytes of positions already; the bound keeps 3·count·4 in 64 bits.
    if (count.get<std::uint64_t>() > kMaxCount)
      r.fail("\"count\" is " + std::to_string(count.get<std::uint64_t>()) + ", more than " +
             std::to_string(kMaxCount) + " points");
    count_ = count.get<std::uint64_t>();
    field_ = r.string(root, "field");
    if (root.contains("points")) points_file_ = r.string(root, "points");
    if (root.contains("grid")) {
      const json& g = root["grid"];
      const json& dims = r.member(g, "dims", "grid: ");
      if (!dims.is_array() || dims.size() != 3) r.fail("grid: \"dims\" must be 3 integers");
      Grid grid;
      for (int a = 0; a < 3; ++a) {
        if (!dims[a].is_number_unsigned() || dims[a].get<std::uint64_t>() == 0 ||
            dims[a].get<std::uint64_t>() > 1u << 30)
          r.fail("grid: \"dims\" must be 3 positive integers");
        grid.dims[a] = dims[a].get<int>();
      }
      grid.origin = r.vec3(g, "origin");
      grid.spacing = r.vec3(g, "spacing");
      const std::uint64_t nodes = grid_node_count(grid.dims, file.string() + ": grid");
      if (nodes != count_)
        r.fail("grid has " + std::to_string(nodes) + " points, \"count\" is " +
               std::to_string(count_));
      grid_ = grid;
    }
    const json& steps = r.member(root, "steps", "");
    if (!steps.is_array() || steps.empty()) r.fail("\"steps\" must be a non-empty array");
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const std::string where = "step " + std::to_string(i) + ": ";
      RawStep step;
      step.time = r.number(r.member(steps[i], "time", where), where + "\"time\"");
      step.values_file = r.string(steps[i], "values", where);
      if (steps[i].contains("points")) step.points_file = r.string(steps[i], "points", where);
      steps_.push_back(std::move(step));
    }
  }

  PointSet load_points(const std::string& name) const {
    const fs::path file = dir_ / name;
    const std::vector<float> xyz = read_float32_file(file, 3 * count_);
    PointSet points;
    points.positions.resize(count_);
    for (std::size_t i = 0; i < count_; ++i)
      points.positions[i] = Vec3{xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
    return points;
  }

  std::shared_ptr<const PointSet> series_points() {
    if (shared_points_) return shared_points_;
    if (points_file_.empty()) {
      shared_points_ = std::make_shared<const PointSet>(PointSet::from_grid(*grid_));
    } else {
      PointSet points = load_points(points_file_);
      if (grid_) {
        if (points.positions != PointSet::from_grid(*grid_).positions)
          throw Error((dir_ / points_file_).string() + ": positions differ from the \"grid\" of " +
                      json_file_.string());
        points.grid = grid_;
      }
      shared_points_ = std::make_shared<const PointSet>(std::move(points));
    }
    return shared_points_;
  }

  // Moving points: consecutive steps naming the same file share one PointSet.
  std::shared_ptr<const PointSet> step_points(const std::string& name) {
    if (name == points_file_) return series_points();
    if (name != last_points_file_ || !last_points_) {
      last_points_ = std::make_shared<const PointSet>(load_points(name));
      last_points_file_ = name;
    }
    return last_points_;
  }

  static constexpr std::uint64_t kMaxCount = std::uint64_t(1) << 58;

  fs::path json_file_, dir_;
  std::string field_;
  bool magnitude_ = false;
  std::uint64_t count_ = 0;
  std::string points_file_;
  std::optional<Grid> grid_;
  std::vector<RawStep> steps_;
  std::shared_ptr<const PointSet> shared_points_;
  std::shared_ptr<const PointSet> last_points_;
  std::string last_points_file_;
};

}  // namespace

std::unique_ptr<Series> open_raw_series(const fs::path& json_file, const ReadOptions& options) {
  return std::make_unique<RawSeries>(json_file, FieldSpec::parse(options.field));
}

}  // namespace funcvol
