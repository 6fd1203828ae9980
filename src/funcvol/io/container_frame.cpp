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

void SectionFraming::write_header(ByteWriter& w, std::uint32_t tag, std::uint64_t length) const {
  w.u32(tag);
  if (compact)
    w.varint(length);
  else
    w.u64(length);
}

void SectionFraming::write_checksum(ByteWriter& w, std::span<const std::uint8_t> payload) const {
  if (compact)
    w.u32(XXH32(payload.data(), payload.size(), 0));
  else
    w.u64(checksum(payload));
}

bool SectionFraming::checksum_matches(std::span<const std::uint8_t> payload,
                                      std::span<const std::uint8_t> stored) const {
  ByteReader r(stored, "checksum");
  if (compact) return r.u32() == XXH32(payload.data(), payload.size(), 0);
  return r.u64() == checksum(payload);
}

}  // namespace funcvol::container
