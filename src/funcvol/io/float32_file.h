// io/float32_file: internal to io/. Flat files of little-endian IEEE float32 (the raw series'
// values and interleaved xyz positions), with size checks whose messages say what was expected.
#pragma once
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace funcvol {

// Throws Error "FILE: no such file" or "FILE: B bytes, expected E (N float32 values)".
void check_float32_file(const std::filesystem::path& file, std::uint64_t float_count);
// Reads exactly float_count floats (after check_float32_file's checks).
std::vector<float> read_float32_file(const std::filesystem::path& file, std::uint64_t float_count);
void write_float32_file(const std::filesystem::path& file, std::span<const float> values);

}  // namespace funcvol
