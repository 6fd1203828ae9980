// io/series_reader: turns what a user names on the command line into a Series read one step at a
// time. Knows the input families (VTK XML/legacy, .pvd collections, funcvol raw series, CSV) and
// how to pick the scalar field; knows nothing of encoding. Never reads all steps at once, never
// fills gradients (data/gradients does), and keeps VTK out of this header.
#pragma once
#include <memory>
#include <string>

#include "funcvol/data/series.h"

namespace funcvol {

struct ReadOptions {
  // Which array becomes the scalar value:
  //   ""               the first point-data array (the first cell-data array if there is none;
  //                    for CSV the first column other than x, y, z, t; for raw the series' field)
  //   "NAME"           the array NAME, point data first, else cell data (values at cell centres)
  //   "NAME:magnitude" the Euclidean norm of a vector array; a vector array without ":magnitude"
  //                    is an error that says so
  std::string field;
  // VTK and CSV inputs: the positions of the points only, every value 0, no array or value
  // column needed (points to evaluate at: export --mesh, eval --points). Raw series read their
  // values as usual.
  bool points_only = false;

  // Throws Error on a malformed field (":magnitude" with no name).
  void validate() const;
};

// The part of ReadOptions::field before an optional ":magnitude" suffix.
struct FieldSpec {
  std::string name;        // "" = the default array
  bool magnitude = false;  // ":magnitude" was given
  static FieldSpec parse(const std::string& field);
  std::string to_string() const { return magnitude ? name + ":magnitude" : name; }
};

// spec is one of:
//   a .pvd file                                   steps and times from its DataSet entries
//   a series.json, or a directory that holds one  a funcvol raw series (io/raw_series.h)
//   a directory of .vti/.vtu/.vtp/.vts/.vtr/.vtk or of .csv files   one step per file
//   a glob pattern ("out_*.vtu", quote it)       one step per match
//   a single data file                            one step (a CSV with a t column: one per t)
// Listings and glob matches are in natural order (out_2 before out_10). Without a time in the
// input (pvd timestep, raw "time", CSV t, a VTK "TimeValue" field array), a step's time is its
// index. Throws Error naming spec when it names nothing readable.
std::unique_ptr<Series> open_series(const std::string& spec, const ReadOptions& options = {});

}  // namespace funcvol
