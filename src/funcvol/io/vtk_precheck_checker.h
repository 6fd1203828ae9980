// io/vtk_precheck_checker (internal to io/vtk_precheck): the checker that walks a VTK XML file's
// markup and its arrays' binary headers. vtk_precheck.cpp reads the markup (tags, extents,
// counts, cells); vtk_precheck_data.cpp decodes what of the data the checks need (binary headers,
// base64, zlib blocks, a cell block's last offset). Never decodes a whole array.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "funcvol/core/error.h"
#include "funcvol/core/size_limits.h"

namespace funcvol::vtk_precheck_detail {

// One start tag: its name and where its attributes are.
struct Tag {
  std::string_view name, attributes;
  std::size_t end = 0;  // just past '>'
};

// The value of attribute `key` of a start tag, unquoted; nullopt when absent or malformed.
std::optional<std::string_view> attribute(const Tag& tag, std::string_view key);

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
  std::uint64_t extent_points(std::string_view text, const std::string& what,
                              std::uint64_t* cells) const;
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
    std::string_view format;   // ascii, binary or appended
    std::size_t text = 0;      // ascii / binary: first byte after the tag
    std::uint64_t offset = 0;  // appended: offset into the appended data
    int size = 0;              // bytes per value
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

}  // namespace funcvol::vtk_precheck_detail
