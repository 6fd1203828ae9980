// open_series: decides which input family a spec names; the families live in vtk_reader.cpp,
// pvd_reader.cpp, raw_series_reader.cpp and csv_reader.cpp.
#include "funcvol/io/series_reader.h"

#include <glob.h>

#include <set>

#include <cctype>
#include <fstream>

#include "funcvol/core/error.h"
#include "funcvol/io/natural_order.h"
#include "funcvol/io/series_sources.h"

namespace funcvol {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kMagnitudeSuffix = ":magnitude";

bool has_glob_characters(const std::string& spec) {
  return spec.find_first_of("*?[") != std::string::npos;
}

std::vector<fs::path> expand_glob(const std::string& pattern) {
  glob_t matches{};
  const int status = ::glob(pattern.c_str(), GLOB_NOSORT, nullptr, &matches);
  std::vector<fs::path> files;
  if (status == 0)
    for (std::size_t i = 0; i < matches.gl_pathc; ++i) files.emplace_back(matches.gl_pathv[i]);
  ::globfree(&matches);
  if (status == GLOB_NOMATCH || (status == 0 && files.empty()))
    throw Error("'" + pattern + "': no files match");
  if (status != 0) throw Error("'" + pattern + "': cannot expand the pattern");
  natural_sort(files);
  return files;
}

// A list of data files (a directory listing or glob matches): all VTK or all CSV.
std::unique_ptr<Series> open_file_list(std::vector<fs::path> files, const ReadOptions& options,
                                       const std::string& what) {
  std::size_t vtk = 0, csv = 0;
  // Pieces that a partitioned file in the list names are that file's step, not steps of their own.
  std::set<fs::path> pieces;
  for (const fs::path& f : files)
    if (is_partitioned_vtk_file(f))
      for (const fs::path& piece : partitioned_pieces(f)) pieces.insert(piece.lexically_normal());
  if (!pieces.empty())
    std::erase_if(files, [&](const fs::path& f) { return pieces.count(f.lexically_normal()) > 0; });
  for (const fs::path& f : files) {
    if (is_vtk_data_file(f) || is_partitioned_vtk_file(f))
      ++vtk;
    else if (is_csv_file(f))
      ++csv;
    else
      throw Error(what + ": " + f.string() +
                  " is not a VTK (.vti .vtu .vtp .vts .vtr .vtk, partitioned .pvtu .pvtp .pvti "
                  ".pvts .pvtr .vtm) or .csv file");
  }
  if (vtk > 0 && csv > 0)
    throw Error(what + ": mixes " + std::to_string(vtk) + " VTK files and " + std::to_string(csv) +
                " CSV files; name one kind (a glob such as 'out_*.vtu')");
  if (csv > 0) return open_csv_series(std::move(files), options, "CSV files " + what);
  std::vector<VtkStep> steps;
  for (const fs::path& f : files) steps.push_back(VtkStep{step_files(f), 0, false});
  return open_vtk_series(std::move(steps), options, "VTK files " + what);
}

std::unique_ptr<Series> open_directory(const fs::path& dir, const ReadOptions& options) {
  if (fs::is_regular_file(dir / "series.json"))
    return open_raw_series(dir / "series.json", options);
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const fs::path& p = entry.path();
    if (is_vtk_data_file(p) || is_partitioned_vtk_file(p) || is_csv_file(p)) files.push_back(p);
  }
  if (files.empty())
    throw Error(dir.string() +
                ": no series.json and no .vti/.vtu/.vtp/.vts/.vtr/.vtk/.csv files in it");
  natural_sort(files);
  return open_file_list(std::move(files), options, dir.string());
}

bool is_raw_series_json(const fs::path& file) {
  if (file.filename() == "series.json") return true;
  std::ifstream in(file);
  std::string head(256, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find("funcvol-raw-series") != std::string::npos;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

FieldSpec FieldSpec::parse(const std::string& field) {
  FieldSpec spec;
  spec.name = field;
  if (field.size() >= kMagnitudeSuffix.size() &&
      field.compare(field.size() - kMagnitudeSuffix.size(), kMagnitudeSuffix.size(),
                    kMagnitudeSuffix) == 0) {
    spec.name = field.substr(0, field.size() - kMagnitudeSuffix.size());
    spec.magnitude = true;
    if (spec.name.empty()) throw Error("field '" + field + "': no array name before ':magnitude'");
  }
  return spec;
}

void ReadOptions::validate() const { FieldSpec::parse(field); }

bool is_csv_file(const fs::path& path) { return lower(path.extension().string()) == ".csv"; }

std::shared_ptr<const PointSet> share_points(const std::shared_ptr<const PointSet>& previous,
                                             PointSet next) {
  if (previous) {
    if (previous->grid && next.grid) {
      if (*previous->grid == *next.grid) return previous;
    } else if (!previous->grid && !next.grid && previous->positions == next.positions) {
      return previous;
    }
  }
  return std::make_shared<const PointSet>(std::move(next));
}

std::unique_ptr<Series> open_series(const std::string& spec, const ReadOptions& options) {
  if (spec.empty()) throw Error("no input given");
  options.validate();  // a malformed field fails before any file is touched
  const fs::path path(spec);
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    if (has_glob_characters(spec))
      return open_file_list(expand_glob(spec), options, "'" + spec + "'");
    throw Error(spec + ": no such file or directory");
  }
  if (fs::is_directory(path)) return open_directory(path, options);
  // Reading a FIFO or a device would block or never end.
  if (!fs::is_regular_file(path, ec))
    throw Error(spec + ": not a regular file (a FIFO, device or socket)");
  const std::string ext = lower(path.extension().string());
  if (ext == ".pvd") return open_vtk_series(read_pvd(path), options, "pvd " + spec);
  if (ext == ".json") {
    if (!is_raw_series_json(path))
      throw Error(spec +
                  ": not a funcvol raw series (expected \"format\": \"funcvol-raw-series\")");
    return open_raw_series(path, options);
  }
  if (is_vtk_data_file(path) || is_partitioned_vtk_file(path))
    return open_vtk_series({VtkStep{step_files(path), 0, false}}, options, "VTK file " + spec);
  if (is_csv_file(path)) return open_csv_series({path}, options, "CSV file " + spec);
  throw Error(spec +
              ": unknown input type (expected .pvd, series.json, .vti/.vtu/.vtp/.vts/.vtr/"
              ".vtk, partitioned .pvtu/.pvtp/.pvti/.pvts/.pvtr/.vtm, .csv, a directory of those, "
              "or a glob pattern)");
}

}  // namespace funcvol
