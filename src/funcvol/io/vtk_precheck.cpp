#include "funcvol/io/vtk_precheck.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <optional>
#include <vector>

#include "funcvol/core/error.h"
#include "funcvol/io/vtk_precheck_checker.h"

namespace funcvol {

namespace vtk_precheck_detail {

std::optional<std::string_view> attribute(const Tag& tag, std::string_view key) {
  std::size_t at = 0;
  while ((at = tag.attributes.find(key, at)) != std::string_view::npos) {
    const bool starts = at == 0 || tag.attributes[at - 1] == ' ' ||
                        tag.attributes[at - 1] == '\t' || tag.attributes[at - 1] == '\n' ||
                        tag.attributes[at - 1] == '\r';
    std::size_t p = at + key.size();
    at = p;
    if (!starts || p >= tag.attributes.size() || tag.attributes[p] != '=') continue;
    if (++p >= tag.attributes.size()) return std::nullopt;
    const char quote = tag.attributes[p];
    if (quote != '"' && quote != '\'') return std::nullopt;
    const std::size_t close = tag.attributes.find(quote, p + 1);
    if (close == std::string_view::npos) return std::nullopt;
    return tag.attributes.substr(p + 1, close - p - 1);
  }
  return std::nullopt;
}

std::optional<Tag> Checker::next_tag(std::size_t& at) const {
  while (true) {
    const std::size_t open = bytes_.find('<', at);
    if (open == std::string_view::npos) return std::nullopt;
    const std::size_t close = bytes_.find('>', open);
    if (close == std::string_view::npos) fail("markup ends inside a tag");
    at = close + 1;
    std::string_view inner = bytes_.substr(open + 1, close - open - 1);
    if (inner.empty() || inner[0] == '/' || inner[0] == '?' || inner[0] == '!') continue;
    std::size_t n = 0;
    while (n < inner.size() && inner[n] != ' ' && inner[n] != '\t' && inner[n] != '\n' &&
           inner[n] != '\r' && inner[n] != '/')
      ++n;
    return Tag{inner.substr(0, n), inner.substr(n), at};
  }
}

std::int64_t Checker::integer(std::string_view text, const std::string& what) const {
  while (!text.empty() && (text.front() == ' ' || text.front() == '+')) text.remove_prefix(1);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end == text.data())
    fail(what + " \"" + std::string(text.substr(0, 40)) + "\" is not an integer that fits 64 bits");
  return v;
}

std::uint64_t Checker::count(const Tag& tag, std::string_view key) const {
  const auto text = attribute(tag, key);
  if (!text) return 0;
  const std::int64_t v = integer(*text, std::string(key));
  if (v < 0) fail(std::string(key) + " is negative (" + std::to_string(v) + ")");
  return std::uint64_t(v);
}

std::uint64_t Checker::extent_points(std::string_view text, const std::string& what,
                                     std::uint64_t* cells) const {
  std::array<std::int64_t, 6> e{};
  std::size_t at = 0;
  for (int i = 0; i < 6; ++i) {
    while (at < text.size() && (text[at] == ' ' || text[at] == '\t' || text[at] == '\n')) ++at;
    std::size_t end = at;
    while (end < text.size() && text[end] != ' ' && text[end] != '\t' && text[end] != '\n') ++end;
    if (end == at) fail(what + " needs 6 integers");
    e[std::size_t(i)] = integer(text.substr(at, end - at), what);
    at = end;
  }
  std::optional<std::uint64_t> points = 1, cell_count = 1;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t lo = e[std::size_t(2 * a)], hi = e[std::size_t(2 * a + 1)];
    // VTK keeps extents and their point counts in int: beyond that it wraps.
    if (lo < -(std::int64_t(1) << 30) || hi > (std::int64_t(1) << 30) || hi < lo - 1)
      fail(what + " " + std::to_string(lo) + " " + std::to_string(hi) + " is not a valid range");
    const std::uint64_t n = std::uint64_t(hi - lo + 1);
    points = points ? checked_mul(*points, n) : std::nullopt;
    cell_count = cell_count ? checked_mul(*cell_count, n > 1 ? n - 1 : 1) : std::nullopt;
  }
  if (!points || *points > (std::uint64_t(1) << 40)) fail(what + " declares more than 2⁴⁰ points");
  if (cells) *cells = *cell_count;
  return *points;
}

void Checker::data_array(const Tag& tag, std::uint64_t tuples, bool tuples_known) {
  static const std::pair<std::string_view, int> sizes[] = {
      {"Int8", 1},   {"UInt8", 1}, {"Int16", 2},  {"UInt16", 2},  {"Int32", 4},
      {"UInt32", 4}, {"Int64", 8}, {"UInt64", 8}, {"Float32", 4}, {"Float64", 8},
      {"String", 1}, {"Char", 1},  {"Bit", 1}};
  const std::string_view type = attribute(tag, "type").value_or("Float32");
  int size = 0;
  for (const auto& [t, s] : sizes)
    if (t == type) size = s;
  if (size == 0) fail("a DataArray of unknown type \"" + std::string(type.substr(0, 20)) + "\"");
  std::uint64_t components = count(tag, "NumberOfComponents");
  if (components == 0) components = 1;
  if (components > 4096) fail("a DataArray declares " + std::to_string(components) + " components");
  if (const std::uint64_t declared = count(tag, "NumberOfTuples"); declared > 0)
    tuples = declared, tuples_known = true;
  std::optional<std::uint64_t> expected = checked_mul(tuples, components);
  if (expected) expected = checked_mul(*expected, std::uint64_t(size));
  if (!expected) fail("a DataArray's size overflows 64 bits");
  if (tuples_known && type != "String" && type != "Bit") {
    decoded_total_ = checked_add(decoded_total_, *expected).value_or(UINT64_MAX);
  } else {
    tuples_known = false;
  }
  const std::string_view format = attribute(tag, "format").value_or("ascii");
  if (in_cells_ && !cell_blocks_.empty()) {
    const std::string_view name = attribute(tag, "Name").value_or("");
    ArrayRef ref{format, tag.end, count(tag, "offset"), size, type.front() == 'I'};
    if (name == "offsets") cell_blocks_.back().offsets = ref;
    if (name == "connectivity") cell_blocks_.back().connectivity = ref;
  }
  if (format == "appended") {
    appended_arrays_.push_back({count(tag, "offset"), *expected, tuples_known});
  } else if (format == "binary") {
    // The base64 text follows the tag; its header says how much it holds.
    const std::size_t close = bytes_.find('<', tag.end);
    const std::uint64_t available =
        (close == std::string_view::npos ? bytes_.size() : close) - tag.end;
    const std::size_t words = compressed_ ? 3 + 4096 : 1;
    binary_header(base64_prefix(tag.end, words * std::size_t(header_bytes_)), available, *expected,
                  tuples_known, true);
  }
}

void Checker::check_cells() const {
  for (const CellBlock& c : cell_blocks_) {
    if (!c.offsets || !c.connectivity) continue;
    const auto last = last_value(*c.offsets);
    if (!last) continue;
    if (*last < 0) fail("a cell block's offsets end at " + std::to_string(*last));
    // VTK allocates the connectivity from the last offset before it reads it.
    budget_.require(checked_mul(std::uint64_t(*last), 8), name_ + ": the cell connectivity");
    const std::uint64_t room = bytes_.size() * (compressed_ ? expansion_ : 1);
    if (std::uint64_t(*last) > room)
      fail("a cell block's offsets end at " + std::to_string(*last) +
           ", more connectivity than a " + std::to_string(bytes_.size()) + "-byte file can hold");
  }
}

void Checker::run() {
  std::size_t at = 0;
  std::uint64_t points = 0, cells = 0;
  bool in_points = false, in_cell_data = false, in_point_data = false;
  while (auto tag = next_tag(at)) {
    const std::string_view n = tag->name;
    if (n == "VTKFile") {
      const auto header = attribute(*tag, "header_type").value_or("UInt32");
      if (header == "UInt64")
        header_bytes_ = 8;
      else if (header != "UInt32")
        fail("header_type \"" + std::string(header.substr(0, 20)) + "\" is not UInt32 or UInt64");
      little_endian_ = attribute(*tag, "byte_order").value_or("LittleEndian") != "BigEndian";
      const auto compressor = attribute(*tag, "compressor");
      compressed_ = compressor.has_value() && !compressor->empty();
      zlib_ = compressor == "vtkZLibDataCompressor";
      if (compressed_) {
        // zlib expands at most ~1032:1, LZ4 ~255:1; LZMA further.
        expansion_ = *compressor == "vtkLZMADataCompressor" ? 1u << 16 : 1100;
      }
    } else if (n == "ImageData" || n == "RectilinearGrid" || n == "StructuredGrid") {
      if (const auto whole = attribute(*tag, "WholeExtent"))
        extent_points(*whole, "WholeExtent", nullptr);
    } else if (n == "Piece") {
      if (const auto extent = attribute(*tag, "Extent")) {
        points = extent_points(*extent, "Piece Extent", &cells);
      } else {
        points = count(*tag, "NumberOfPoints");
        cells = 0;
        for (std::string_view key :
             {"NumberOfCells", "NumberOfVerts", "NumberOfLines", "NumberOfStrips", "NumberOfPolys"})
          cells = checked_add(cells, count(*tag, key)).value_or(UINT64_MAX);
        if (points > (std::uint64_t(1) << 40) || cells > (std::uint64_t(1) << 40))
          fail("a Piece declares more than 2⁴⁰ points or cells");
      }
    } else if (n == "Points") {
      in_points = true, in_point_data = in_cell_data = in_cells_ = false;
    } else if (n == "Coordinates") {
      // A rectilinear grid's x, y and z axes: nx, ny, nz values, not one per point.
      in_points = in_point_data = in_cell_data = in_cells_ = false;
    } else if (n == "PointData") {
      in_point_data = true, in_cell_data = in_cells_ = false;
    } else if (n == "CellData") {
      in_cell_data = true, in_point_data = in_cells_ = false;
    } else if (n == "Cells" || n == "Verts" || n == "Lines" || n == "Strips" || n == "Polys") {
      in_points = in_point_data = in_cell_data = false;
      in_cells_ = true;
      cell_blocks_.emplace_back();
    } else if (n == "DataArray") {
      const bool known = in_points || in_point_data || in_cell_data;
      data_array(*tag, in_cell_data ? cells : points, known);
      in_points = false;
    } else if (n == "AppendedData") {
      appended_base64_ = attribute(*tag, "encoding").value_or("base64") != "raw";
      // VTK takes the first byte after the tag's whitespace as the '_' and reads from the next
      // one, whatever it is: anything else there and it reads other headers than ours would.
      std::size_t underscore = tag->end;
      while (underscore < bytes_.size() &&
             (bytes_[underscore] == ' ' || bytes_[underscore] == '\n' ||
              bytes_[underscore] == '\r' || bytes_[underscore] == '\t'))
        ++underscore;
      if (underscore >= bytes_.size() || bytes_[underscore] != '_')
        fail("AppendedData does not start with '_'");
      appended_ = underscore + 1;
      break;  // what follows is data
    }
  }
  budget_.require(decoded_total_, name_ + ": its arrays");
  if (appended_arrays_.empty()) return check_cells();
  if (appended_ == std::string_view::npos)
    fail("arrays are \"appended\" but there is no AppendedData");
  const std::uint64_t data = bytes_.size() - appended_;
  for (const Pending& a : appended_arrays_) {
    if (a.offset >= data)
      fail("an appended array's offset " + std::to_string(a.offset) +
           " lies past the end of the file");
    const std::size_t start = appended_ + std::size_t(a.offset);
    const std::uint64_t available = data - a.offset;
    const std::size_t words = compressed_ ? 3 + 4096 : 1;
    const std::size_t want = words * std::size_t(header_bytes_);
    std::vector<std::uint8_t> head;
    if (appended_base64_) {
      head = base64_prefix(start, want);
    } else {
      const std::size_t n = std::size_t(std::min<std::uint64_t>(want, available));
      head.assign(bytes_.begin() + std::ptrdiff_t(start),
                  bytes_.begin() + std::ptrdiff_t(start + n));
    }
    binary_header(head, available, a.expected, a.expected_known, appended_base64_);
  }
  check_cells();
}

}  // namespace vtk_precheck_detail

using vtk_precheck_detail::Checker;

void precheck_vtk_xml(std::string_view bytes, const std::string& name, const MemoryBudget& budget) {
  Checker(bytes, name, budget).run();
}

void precheck_vtk_xml_file(const std::filesystem::path& file, const MemoryBudget& budget) {
  const int fd = ::open(file.c_str(), O_RDONLY);
  if (fd < 0) throw Error(file.string() + ": cannot open");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw Error(file.string() + ": not a regular file");
  }
  if (st.st_size == 0) {
    ::close(fd);
    throw Error(file.string() + ": empty file");
  }
  void* map = ::mmap(nullptr, std::size_t(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) throw Error(file.string() + ": cannot map it for reading");
  try {
    precheck_vtk_xml(std::string_view(static_cast<const char*>(map), std::size_t(st.st_size)),
                     file.string(), budget);
  } catch (...) {
    ::munmap(map, std::size_t(st.st_size));
    throw;
  }
  ::munmap(map, std::size_t(st.st_size));
}

}  // namespace funcvol
