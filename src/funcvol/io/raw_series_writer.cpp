#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "funcvol/core/error.h"
#include "funcvol/io/float32_file.h"
#include "funcvol/io/raw_series.h"

namespace funcvol {
namespace fs = std::filesystem;

namespace {

std::string file_stem_for(const std::string& field) {
  std::string stem = field;
  for (char& c : stem) {
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                       c == '_' || c == '-';
    if (!plain) c = '_';
  }
  return stem;
}

void write_positions(const fs::path& file, const PointSet& points) {
  std::vector<float> xyz;
  xyz.reserve(points.size() * 3);
  // The raw layout stores float32 positions (io/raw_series.h).
  for (const Vec3& p : points.positions)
    xyz.insert(xyz.end(), {float(p.x), float(p.y), float(p.z)});
  write_float32_file(file, xyz);
}

nlohmann::json vec3_json(Vec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); }

}  // namespace

RawSeriesWriter::RawSeriesWriter(fs::path dir, std::string field,
                                 std::shared_ptr<const PointSet> points, bool overwrite)
    : output_(std::move(dir), overwrite, OutputKind::Directory),
      field_(std::move(field)),
      file_stem_(file_stem_for(field_)),
      points_(std::move(points)) {
  const std::string where = output_.target().string();
  if (field_.empty()) throw Error(where + ": raw series needs a field name");
  if (!points_ || points_->size() == 0) throw Error(where + ": raw series needs points");
  if (points_->grid && points_->grid->point_count() != points_->size())
    throw Error(where + ": grid of " + std::to_string(points_->grid->point_count()) +
                " points but " + std::to_string(points_->size()) + " positions");
  std::error_code ec;
  fs::create_directory(output_.temp_path(), ec);
  if (ec) throw Error(output_.temp_path().string() + ": cannot create directory: " + ec.message());
  mark_output_directory(output_.temp_path());
  if (!points_->grid) write_positions(output_.temp_path() / "points.f32", *points_);
}

void RawSeriesWriter::write_step(double time, std::span<const float> values) {
  write_step(time, values, points_);
}

void RawSeriesWriter::write_step(double time, std::span<const float> values,
                                 const std::shared_ptr<const PointSet>& points) {
  const std::string where = output_.target().string();
  if (finished_) throw Error(where + ": write_step after finish");
  if (!points || points->size() != points_->size())
    throw Error(where + ": step " + std::to_string(steps_.size()) + " has " +
                std::to_string(points ? points->size() : 0) + " points, the series has " +
                std::to_string(points_->size()));
  if (values.size() != points_->size())
    throw Error(where + ": step " + std::to_string(steps_.size()) + " has " +
                std::to_string(values.size()) + " values for " + std::to_string(points_->size()) +
                " points");
  StepEntry entry{time, fmt::format("{}_{:04d}.f32", file_stem_, steps_.size()), ""};
  const bool own_points = points != points_ && points->positions != points_->positions;
  if (own_points) {
    if (points != last_step_points_) {
      last_step_points_ = points;
      last_step_points_file_ = fmt::format("points_{:04d}.f32", steps_.size());
      write_positions(output_.temp_path() / last_step_points_file_, *points);
    }
    entry.points_file = last_step_points_file_;
  }
  write_float32_file(output_.temp_path() / entry.values_file, values);
  steps_.push_back(std::move(entry));
}

void RawSeriesWriter::finish() {
  const std::string where = output_.target().string();
  if (finished_) return;
  if (steps_.empty()) throw Error(where + ": no steps written");
  nlohmann::json json;
  json["format"] = kRawSeriesFormat;
  json["version"] = kRawSeriesVersion;
  json["count"] = points_->size();
  json["field"] = field_;
  if (points_->grid) {
    const Grid& g = *points_->grid;
    json["grid"] = {
        {"dims", g.dims}, {"origin", vec3_json(g.origin)}, {"spacing", vec3_json(g.spacing)}};
  } else {
    json["points"] = "points.f32";
  }
  nlohmann::json steps = nlohmann::json::array();
  for (const StepEntry& s : steps_) {
    nlohmann::json step = {{"time", s.time}, {"values", s.values_file}};
    if (!s.points_file.empty()) step["points"] = s.points_file;
    steps.push_back(std::move(step));
  }
  json["steps"] = std::move(steps);
  const fs::path json_file = output_.temp_path() / "series.json";
  {
    std::ofstream out(json_file, std::ios::trunc);
    out << json.dump(1) << '\n';
    out.close();
    if (!out) throw Error(json_file.string() + ": write failed (disk full?)");
  }
  output_.commit();
  finished_ = true;
}

void write_raw_series(const fs::path& dir, Series& series, const std::string& field,
                      bool overwrite) {
  if (series.step_count() == 0) throw Error(series.description() + ": no steps");
  Samples first = series.read_step(0);
  RawSeriesWriter writer(dir, field, first.points, overwrite);
  writer.write_step(first.time, first.values, first.points);
  for (std::size_t i = 1; i < series.step_count(); ++i) {
    Samples step = series.read_step(i);
    writer.write_step(step.time, step.values, step.points);
  }
  writer.finish();
}

}  // namespace funcvol
