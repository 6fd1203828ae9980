#include "funcvol/io/vtk_precheck.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <optional>
#include <vector>

#include <zlib.h>

#include "funcvol/core/error.h"

namespace funcvol {

namespace {

// One start tag: its name and where its attributes are.
struct Tag {
  std::string_view name, attributes;
  std::size_t end = 0;  // just past '>'
};

std::optional<std::string_view> attribute(const Tag& tag, std::string_view key) {
  std::size_t at = 0;
  while ((at = tag.attributes.find(key, at)) != std::string_view::npos) {
    const bool starts = at == 0 || tag.attributes[at - 1] == ' ' || tag.attributes[at - 1] == '\t' ||
                        tag.attributes[at - 1] == '\n' || tag.attributes[at - 1] == '\r';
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

class Checker {
 public:
  Checker(std::string_view bytes, std::string name, const MemoryBudget& budget)
      : bytes_(bytes), name_(std::move(name)), budget_(budget) {}
  void run();

 private:
  [[noreturn]] void fail(const std::string& problem) const { throw Error(name_ + ": " + problem); }
  std::optional<Tag> next_tag(std::size_t& at) const;
  std::int64_t integer(std::string_view text, const std::string& what) const;
  std::uint64_t count(const Tag& tag, std::string_view key) const;
  std::uint64_t extent_points(std::string_view text, const std::string& what, std::uint64_t* cells) const;
  void data_array(const Tag& tag, std::uint64_t tuples, bool tuples_known);
  std::vector<std::uint8_t> base64_prefix(std::size_t at, std::size_t bytes_wanted) const;
  void binary_header(const std::vector<std::uint8_t>& head, std::uint64_t available,
                     std::uint64_t expected, bool expected_known, bool base64);

  std::string_view bytes_;
  std::string name_;
  MemoryBudget budget_;
  int header_bytes_ = 4;  // header_type UInt32 or UInt64
  bool compressed_ = false;
  std::uint64_t expansion_ = 1;  // how far the compressor can expand a byte
  bool little_endian_ = true;
  std::size_t appended_ = std::string_view::npos;  // first byte after "_" of <AppendedData>
  bool appended_base64_ = false;
  std::uint64_t decoded_total_ = 0;
  struct Pending {
    std::uint64_t offset, expected;
    bool expected_known;
  };
  std::vector<Pending> appended_arrays_;
  // Where an array's data is, to decode a value of it (cell offsets).
  struct ArrayRef {
    std::string_view format;  // ascii, binary or appended
    std::size_t text = 0;     // ascii / binary: first byte after the tag
    std::uint64_t offset = 0; // appended: offset into the appended data
    int size = 0;             // bytes per value
    bool is_signed = true;
  };
  // A cell block's offsets and connectivity: VTK sizes the connectivity from the last offset,
  // which is data, not markup, so the check must decode it.
  struct CellBlock {
    std::optional<ArrayRef> offsets, connectivity;
  };
  std::vector<CellBlock> cell_blocks_;
  bool in_cells_ = false;
  bool zlib_ = false;
  std::vector<std::uint8_t> array_bytes(const ArrayRef& a, std::size_t max_bytes) const;
  std::optional<std::int64_t> last_value(const ArrayRef& a) const;
  void check_cells() const;
};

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
  if (!points || *points > (std::uint64_t(1) << 40))
    fail(what + " declares more than 2⁴⁰ points");
  if (cells) *cells = *cell_count;
  return *points;
}

void Checker::binary_header(const std::vector<std::uint8_t>& head, std::uint64_t available,
                            std::uint64_t expected, bool expected_known, bool base64) {
  const std::size_t w = std::size_t(header_bytes_);
  auto word = [&](std::size_t i) {
    std::uint64_t v = 0;
    for (std::size_t b = 0; b < w; ++b) {
      const std::size_t at = i * w + (little_endian_ ? b : w - 1 - b);
      v |= std::uint64_t(head[at]) << (8 * b);
    }
    return v;
  };
  // Encoded bytes per decoded byte: base64 text is 4/3 as long.
  const std::uint64_t room = base64 ? available / 4 * 3 + 3 : available;
  if (!compressed_) {
    if (head.size() < w) fail("a data array's header runs past the end of the file");
    const std::uint64_t n = word(0);
    if (n > room) fail("a data array declares " + std::to_string(n) + " bytes; the file has " +
                       std::to_string(room) + " after it");
    if (expected_known && n != expected)
      fail("a data array holds " + std::to_string(n) + " bytes, its tuples need " +
           std::to_string(expected));
    return;
  }
  if (head.size() < 3 * w) fail("a compressed data array's header runs past the end of the file");
  const std::uint64_t blocks = word(0), block_size = word(1), last = word(2);
  const auto header = checked_mul(checked_add(blocks, 3).value_or(UINT64_MAX), w);
  if (!header || *header > room)
    fail("a compressed data array declares " + std::to_string(blocks) +
         " blocks; their header alone is larger than the file");
  std::optional<std::uint64_t> decoded = 0;
  if (blocks > 0) {
    decoded = checked_mul(blocks - 1, block_size);
    if (decoded) decoded = checked_add(*decoded, last == 0 ? block_size : last);
  }
  if (!decoded || *decoded > checked_mul(bytes_.size(), expansion_).value_or(UINT64_MAX))
    fail("a compressed data array claims " + (decoded ? std::to_string(*decoded) : "2⁶⁴+") +
         " bytes, more than its compressor can make of a " + std::to_string(bytes_.size()) +
         "-byte file");
  if (expected_known && *decoded != expected)
    fail("a compressed data array decodes to " + std::to_string(*decoded) +
         " bytes, its tuples need " + std::to_string(expected));
  if (head.size() >= *header) {
    std::uint64_t sum = 0;
    for (std::uint64_t b = 0; b < blocks; ++b) sum = checked_add(sum, word(std::size_t(3 + b))).value_or(UINT64_MAX);
    if (checked_add(sum, *header).value_or(UINT64_MAX) > room)
      fail("a compressed data array's blocks (" + std::to_string(sum) +
           " bytes) run past the end of the file");
  }
}

void Checker::data_array(const Tag& tag, std::uint64_t tuples, bool tuples_known) {
  static const std::pair<std::string_view, int> sizes[] = {
      {"Int8", 1},   {"UInt8", 1},   {"Int16", 2},  {"UInt16", 2},  {"Int32", 4},
      {"UInt32", 4}, {"Int64", 8},   {"UInt64", 8}, {"Float32", 4}, {"Float64", 8},
      {"String", 1}, {"Char", 1},    {"Bit", 1}};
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
    binary_header(base64_prefix(tag.end, words * std::size_t(header_bytes_)), available,
                  *expected, tuples_known, true);
  }
}

// Up to `wanted` bytes decoded from the base64 text at `at`, chunk after chunk: VTK encodes a
// compressed array's header and its data as separate base64 streams, each with its own padding.
std::vector<std::uint8_t> Checker::base64_prefix(std::size_t at, std::size_t wanted) const {
  std::vector<std::uint8_t> out;
  std::size_t i = at;
  std::uint32_t acc = 0;
  int bits = 0;
  for (; i < bytes_.size() && out.size() < wanted; ++i) {
    const char c = bytes_[i];
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    if (c == '=') {
      acc = 0, bits = 0;  // padding ends a chunk; the next one starts afresh
      continue;
    }
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    if (v < 0) break;
    acc = (acc << 6) | std::uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(std::uint8_t(acc >> bits));
    }
  }
  return out;
}

// The array's binary stream (its header, then its data) up to `max_bytes`: the bytes themselves
// for raw appended data, else decoded from base64.
std::vector<std::uint8_t> Checker::array_bytes(const ArrayRef& a, std::size_t max_bytes) const {
  std::vector<std::uint8_t> out;
  if (a.format == "appended" && !appended_base64_) {
    const std::size_t start = appended_ + std::size_t(a.offset);
    if (start > bytes_.size()) return out;
    const std::size_t n = std::min(max_bytes, bytes_.size() - start);
    out.assign(bytes_.begin() + std::ptrdiff_t(start), bytes_.begin() + std::ptrdiff_t(start + n));
    return out;
  }
  return base64_prefix(a.format == "appended" ? appended_ + std::size_t(a.offset) : a.text,
                       max_bytes);
}

std::optional<std::int64_t> Checker::last_value(const ArrayRef& a) const {
  if (a.size != 4 && a.size != 8) return std::nullopt;
  if (a.format == "ascii") {
    const std::size_t close = bytes_.find('<', a.text);
    std::string_view text = bytes_.substr(a.text, (close == std::string_view::npos ? bytes_.size() : close) - a.text);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
    const std::size_t space = text.find_last_of(" \t\r\n");
    text = space == std::string_view::npos ? text : text.substr(space + 1);
    if (text.empty()) return std::nullopt;
    return integer(text, "a cell offset");
  }
  const std::size_t w = std::size_t(header_bytes_);
  auto word = [&](const std::vector<std::uint8_t>& b, std::size_t at, std::size_t width) {
    std::uint64_t v = 0;
    for (std::size_t k = 0; k < width; ++k)
      v |= std::uint64_t(b[at + (little_endian_ ? k : width - 1 - k)]) << (8 * k);
    return v;
  };
  const std::size_t limit = std::size_t(std::min<std::uint64_t>(bytes_.size(), budget_.limit()));
  std::vector<std::uint8_t> data;
  if (!compressed_) {
    const std::vector<std::uint8_t> head = array_bytes(a, w);
    if (head.size() < w) return std::nullopt;
    const std::uint64_t n = word(head, 0, w);
    if (n < std::uint64_t(a.size) || n > limit) return std::nullopt;  // the header check says why
    if (a.format == "appended" && !appended_base64_) {
      // Raw: the last value in place, nothing copied.
      const std::uint64_t at = appended_ + a.offset + w + n - std::uint64_t(a.size);
      if (at + std::uint64_t(a.size) > bytes_.size()) return std::nullopt;
      data.assign(bytes_.begin() + std::ptrdiff_t(at), bytes_.begin() + std::ptrdiff_t(at + a.size));
    } else {
      const std::vector<std::uint8_t> s = array_bytes(a, std::size_t(w + n));
      if (s.size() < w + n) return std::nullopt;
      data.assign(s.end() - a.size, s.end());
    }
  } else {
    if (!zlib_) return std::nullopt;  // LZ4 / LZMA: not decoded here
    const std::vector<std::uint8_t> s = array_bytes(a, limit);
    if (s.size() < 3 * w) return std::nullopt;
    const std::uint64_t blocks = word(s, 0, w), block = word(s, w, w), last = word(s, 2 * w, w);
    if (blocks == 0 || (3 + blocks) * w > s.size()) return std::nullopt;
    std::uint64_t at = (3 + blocks) * w;
    for (std::uint64_t b = 0; b + 1 < blocks && at <= s.size(); ++b)
      at = checked_add(at, word(s, std::size_t((3 + b) * w), w)).value_or(UINT64_MAX);
    const std::uint64_t csize = word(s, std::size_t((2 + blocks) * w), w);
    const std::uint64_t usize = last == 0 ? block : last;
    if (at > s.size() || csize > s.size() - at || usize < std::uint64_t(a.size) ||
        usize > (64u << 20))
      return std::nullopt;
    data.resize(std::size_t(usize));
    uLongf got = uLongf(usize);
    if (::uncompress(data.data(), &got, s.data() + at, uLong(csize)) != Z_OK || got != usize)
      fail("a compressed cell-offsets block does not decompress");
    data.erase(data.begin(), data.end() - a.size);
  }
  const std::uint64_t raw = word(data, 0, std::size_t(a.size));
  if (a.size == 4) return a.is_signed ? std::int64_t(std::int32_t(std::uint32_t(raw))) : std::int64_t(raw);
  return std::int64_t(raw);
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
      fail("a cell block's offsets end at " + std::to_string(*last) + ", more connectivity than a " +
           std::to_string(bytes_.size()) + "-byte file can hold");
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
      if (header == "UInt64") header_bytes_ = 8;
      else if (header != "UInt32") fail("header_type \"" + std::string(header.substr(0, 20)) + "\" is not UInt32 or UInt64");
      little_endian_ = attribute(*tag, "byte_order").value_or("LittleEndian") != "BigEndian";
      const auto compressor = attribute(*tag, "compressor");
      compressed_ = compressor.has_value() && !compressor->empty();
      zlib_ = compressor == "vtkZLibDataCompressor";
      if (compressed_) {
        // zlib expands at most ~1032:1, LZ4 ~255:1; LZMA further.
        expansion_ = *compressor == "vtkLZMADataCompressor" ? 1u << 16 : 1100;
      }
    } else if (n == "ImageData" || n == "RectilinearGrid" || n == "StructuredGrid") {
      if (const auto whole = attribute(*tag, "WholeExtent")) extent_points(*whole, "WholeExtent", nullptr);
    } else if (n == "Piece") {
      if (const auto extent = attribute(*tag, "Extent")) {
        points = extent_points(*extent, "Piece Extent", &cells);
      } else {
        points = count(*tag, "NumberOfPoints");
        cells = 0;
        for (std::string_view key : {"NumberOfCells", "NumberOfVerts", "NumberOfLines",
                                     "NumberOfStrips", "NumberOfPolys"})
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
      while (underscore < bytes_.size() && (bytes_[underscore] == ' ' || bytes_[underscore] == '\n' ||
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
  if (appended_ == std::string_view::npos) fail("arrays are \"appended\" but there is no AppendedData");
  const std::uint64_t data = bytes_.size() - appended_;
  for (const Pending& a : appended_arrays_) {
    if (a.offset >= data) fail("an appended array's offset " + std::to_string(a.offset) +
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
      head.assign(bytes_.begin() + std::ptrdiff_t(start), bytes_.begin() + std::ptrdiff_t(start + n));
    }
    binary_header(head, available, a.expected, a.expected_known, appended_base64_);
  }
  check_cells();
}

}  // namespace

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
