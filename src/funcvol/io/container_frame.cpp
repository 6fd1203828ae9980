// Section tags and checksums of the container (docs/FORMAT.md); FRAM payloads are
// codec/frame_bytes.
#include <fmt/format.h>
#include <xxhash.h>

#include "funcvol/io/container_format.h"

namespace funcvol::container {

std::string tag_name(std::uint32_t tag) {
  std::string name;
  for (int i = 0; i < 4; ++i) {
    char c = static_cast<char>((tag >> (8 * i)) & 0xff);
    if (c < 0x20 || c > 0x7e) return fmt::format("0x{:08x}", tag);
    name += c;
  }
  return name;
}

std::uint64_t checksum(std::span<const std::uint8_t> payload) {
  return XXH64(payload.data(), payload.size(), 0);
}

}  // namespace funcvol::container
