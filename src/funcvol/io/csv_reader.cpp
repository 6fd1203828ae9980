// CSV input: a header line, then one sample per row. Columns x, y, z (or ParaView's Points:0..2),
// the value column (ReadOptions::field, else the first column that is not x, y, z or t) and an
// optional t column. One file per step, or one file whose rows are grouped by t (each distinct t
// is a step, in increasing order). A vector exported by ParaView as NAME:0, NAME:1, … is read as
// NAME:magnitude. Steps are read one at a time: opening a file with a t column only scans t.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>

#include "funcvol/core/error.h"
#include "funcvol/io/series_sources.h"

namespace funcvol {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

void split(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  for (std::size_t begin = 0;;) {
    const std::size_t comma = line.find(',', begin);
    fields.push_back(
        trim(line.substr(begin, comma == std::string_view::npos ? line.npos : comma - begin)));
    if (comma == std::string_view::npos) return;
    begin = comma + 1;
  }
}

bool is_blank_or_comment(std::string_view line) {
  line = trim(line);
  return line.empty() || line.front() == '#';
}

struct Layout {
  std::vector<std::string> columns;
  int x = -1, y = -1, z = -1, t = -1;
  std::vector<int> value;  // one column, or the components of a vector
  std::string value_name;  // the field's name (the first value column when none was asked)
};

// Where the data rows start: the byte offset and the 1-based number of the first line after the
// header.
struct Position {
  std::uint64_t offset = 0;
  std::uint64_t line = 1;
};

class CsvFile {
 public:
  // points_only: no value column is needed (x, y, z and t only are read).
  CsvFile(fs::path file, const FieldSpec& field, bool points_only = false)
      : path_(std::move(file)) {
    // Before opening: opening a FIFO blocks until someone writes to it.
    std::error_code ec;
    const fs::file_status st = fs::status(path_, ec);
    if (!fs::exists(st)) throw Error(path_.string() + ": no such file");
    if (!fs::is_regular_file(st))
      throw Error(path_.string() + ": not a regular file (a FIFO, device or directory)");
    in_.open(path_, std::ios::binary);
    if (!in_) throw Error(path_.string() + ": cannot open it");
    read_header(field, points_only);
  }
  const Layout& layout() const { return layout_; }
  const Position& data_start() const { return data_start_; }
  const fs::path& path() const { return path_; }

  void seek(const Position& at) {
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(at.offset));
    next_ = at;
  }
  // The next data row's fields (blank and # lines skipped); false at the end.
  bool next_row(std::vector<std::string_view>& fields, Position& row) {
    while (std::getline(in_, line_)) {
      row = next_;
      next_.offset += line_.size() + 1;
      ++next_.line;
      if (is_blank_or_comment(line_)) continue;
      split(line_, fields);
      if (fields.size() != layout_.columns.size())
        fail(row, std::to_string(fields.size()) + " columns, expected " +
                      std::to_string(layout_.columns.size()));
      return true;
    }
    return false;
  }
  double number(const std::vector<std::string_view>& fields, int column,
                const Position& row) const {
    const std::string_view text = fields[static_cast<std::size_t>(column)];
    double v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    const std::string name = layout_.columns[static_cast<std::size_t>(column)];
    if (text.empty() || ec != std::errc() || end != text.data() + text.size())
      fail(row, "column '" + excerpt(name) + "': '" + excerpt(text) + "' is not a number");
    if (std::isnan(v)) fail(row, "column '" + excerpt(name) + "' is NaN");
    if (std::isinf(v)) fail(row, "column '" + excerpt(name) + "' is infinite");
    return v;
  }
  [[noreturn]] void fail(const Position& row, const std::string& problem) const {
    throw Error(path_.string() + ":" + std::to_string(row.line) + ": " + problem);
  }

 private:
  void read_header(const FieldSpec& field, bool points_only);

  fs::path path_;
  std::ifstream in_;
  std::string line_;
  Layout layout_;
  Position data_start_, next_;
};

void CsvFile::read_header(const FieldSpec& field, bool points_only) {
  std::vector<std::string_view> names;
  Position header;
  do {
    header = next_;
    if (!std::getline(in_, line_)) throw Error(path_.string() + ": empty (no header line)");
    next_.offset += line_.size() + 1;
    ++next_.line;
    // A UTF-8 byte order mark (Excel writes one) is not part of the first column's name.
    if (header.offset == 0 && line_.rfind("\xEF\xBB\xBF", 0) == 0) line_.erase(0, 3);
  } while (is_blank_or_comment(line_));
  data_start_ = next_;
  split(line_, names);
  for (std::string_view n : names) {
    if (n.size() >= 2 && n.front() == '"' && n.back() == '"') n = n.substr(1, n.size() - 2);
    layout_.columns.emplace_back(n);
  }
  const auto& cols = layout_.columns;
  double probe = 0;
  const std::string& first = cols.front();
  if (std::from_chars(first.data(), first.data() + first.size(), probe).ec == std::errc())
    fail(header, "no header line (expected column names such as x,y,z,value)");
  auto find = [&](std::initializer_list<const char*> aliases) {
    for (std::size_t c = 0; c < cols.size(); ++c)
      for (const char* alias : aliases)
        if (lower(cols[c]) == alias) return static_cast<int>(c);
    return -1;
  };
  std::string listing;
  for (std::size_t c = 0; c < cols.size() && c < 20; ++c)
    listing += (listing.empty() ? "" : ", ") + excerpt(cols[c]);
  if (cols.size() > 20) listing += ", … (" + std::to_string(cols.size()) + " columns)";
  layout_.x = find({"x", "points:0"});
  layout_.y = find({"y", "points:1"});
  layout_.z = find({"z", "points:2"});
  // Time is a lower-case "t" or "time" (any case); an upper-case "T" is a value, as temperature
  // usually is.
  layout_.t = find({"time"});
  for (std::size_t c = 0; c < cols.size() && layout_.t < 0; ++c)
    if (cols[c] == "t") layout_.t = static_cast<int>(c);
  if (layout_.t >= 0 && cols[std::size_t(layout_.t)] == field.name) layout_.t = -1;
  if (layout_.x < 0 || layout_.y < 0 || layout_.z < 0)
    fail(header, "needs columns x, y, z (columns: " + listing + ")");
  if (points_only) return;
  std::string name = field.name;
  if (name.empty()) {
    for (std::size_t c = 0; c < cols.size() && name.empty(); ++c)
      if (int(c) != layout_.x && int(c) != layout_.y && int(c) != layout_.z && int(c) != layout_.t)
        name = cols[c];
    if (name.empty()) fail(header, "no value column besides x, y, z, t");
    const std::size_t colon = name.rfind(':');
    if (colon != std::string::npos && name.substr(colon + 1) == "0") name.resize(colon);  // NAME:0
  }
  layout_.value_name = name;
  for (std::size_t c = 0; c < cols.size(); ++c)
    if (cols[c] == name) layout_.value = {static_cast<int>(c)};
  if (layout_.value.empty())
    for (int k = 0;; ++k) {
      auto it = std::find(cols.begin(), cols.end(), name + ":" + std::to_string(k));
      if (it == cols.end()) break;
      layout_.value.push_back(static_cast<int>(it - cols.begin()));
    }
  if (layout_.value.empty())
    fail(header, "field '" + excerpt(name) + "' not found; available: " + listing);
  if (layout_.value.size() > 1 && !field.magnitude)
    fail(header, "field '" + name + "' has " + std::to_string(layout_.value.size()) +
                     " components; add ':magnitude' (field '" + name +
                     ":magnitude') to use its length");
}

// One step: a whole file, or the rows of one t value between two offsets of a file.
struct CsvStep {
  fs::path file;
  std::optional<double> t;  // rows with this t only
  Position begin;
  std::uint64_t end_offset = UINT64_MAX;
};

class CsvSeries final : public Series {
 public:
  CsvSeries(std::vector<CsvStep> steps, FieldSpec field, bool points_only, std::string description)
      : steps_(std::move(steps)),
        field_(std::move(field)),
        points_only_(points_only),
        description_(std::move(description)) {}
  std::size_t step_count() const override { return steps_.size(); }
  std::string field_name() const override { return field_.to_string(); }
  std::vector<std::string> input_files() const override {
    std::vector<std::string> files;
    for (const CsvStep& s : steps_) files.push_back(s.file.string());
    return files;
  }
  std::string description() const override {
    return description_ + " (" + step_count_text(steps_.size()) + "), field " +
           (field_.name.empty() ? std::string("first value column") : field_.to_string());
  }

  Samples read_step(std::size_t i) override {
    if (i >= steps_.size())
      throw Error(description_ + ": step " + std::to_string(i) + " out of range (" +
                  std::to_string(steps_.size()) + " steps)");
    const CsvStep& step = steps_[i];
    CsvFile csv(step.file, field_, points_only_);
    const Layout& layout = csv.layout();
    // The first step read names the field for the rest (and for the file: field_name()).
    if (field_.name.empty() && !points_only_) field_.name = layout.value_name;
    csv.seek(step.t ? step.begin : csv.data_start());
    PointSet points;
    Samples samples;
    std::optional<double> file_time;
    std::vector<std::string_view> fields;
    Position row;
    while (csv.next_row(fields, row) && row.offset < step.end_offset) {
      if (layout.t >= 0) {
        const double t = csv.number(fields, layout.t, row);
        if (step.t && t != *step.t) continue;
        if (!step.t && file_time && t != *file_time)
          csv.fail(row,
                   "t changes within a file of a multi-file series (give one file with a t "
                   "column, or one file per step)");
        file_time = t;
      }
      const Vec3 p{csv.number(fields, layout.x, row), csv.number(fields, layout.y, row),
                   csv.number(fields, layout.z, row)};
      double value = 0;
      if (layout.value.size() == 1 && !field_.magnitude) {
        value = csv.number(fields, layout.value[0], row);
      } else {
        for (int c : layout.value) {
          const double component = csv.number(fields, c, row);
          value += component * component;
        }
        value = std::sqrt(value);
      }
      points.positions.push_back(p);
      samples.values.push_back(static_cast<float>(value));
    }
    samples.points = share_points(last_points_, std::move(points));
    last_points_ = samples.points;
    samples.time = step.t ? *step.t : file_time.value_or(double(i));
    samples.source = step.file.string();
    samples.validate();
    return samples;
  }

 private:
  std::vector<CsvStep> steps_;
  FieldSpec field_;
  bool points_only_ = false;
  std::string description_;
  std::shared_ptr<const PointSet> last_points_;
};

// Scans the t column once: each distinct t becomes a step spanning its first to last row.
std::vector<CsvStep> steps_by_t(const fs::path& file, const FieldSpec& field, bool points_only) {
  CsvFile csv(file, field, points_only);
  std::map<double, CsvStep> by_t;
  std::vector<std::string_view> fields;
  Position row;
  csv.seek(csv.data_start());
  while (csv.next_row(fields, row)) {
    const double t = csv.number(fields, csv.layout().t, row);
    auto [it, added] = by_t.try_emplace(t, CsvStep{file, t, row, 0});
    it->second.end_offset = row.offset + 1;
  }
  std::vector<CsvStep> steps;
  for (auto& [t, step] : by_t) steps.push_back(std::move(step));
  return steps;
}

}  // namespace

std::unique_ptr<Series> open_csv_series(std::vector<fs::path> files, const ReadOptions& options,
                                        std::string description) {
  const FieldSpec field = FieldSpec::parse(options.field);
  if (files.empty()) throw Error(description + ": no CSV files");
  std::vector<CsvStep> steps;
  if (files.size() == 1 && CsvFile(files.front(), field, options.points_only).layout().t >= 0) {
    steps = steps_by_t(files.front(), field, options.points_only);
    if (steps.empty()) throw Error(files.front().string() + ": no data rows");
  } else {
    for (fs::path& f : files) steps.push_back(CsvStep{std::move(f), std::nullopt, {}, UINT64_MAX});
  }
  return std::make_unique<CsvSeries>(std::move(steps), field, options.points_only,
                                     std::move(description));
}

}  // namespace funcvol
