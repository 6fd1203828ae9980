// io/npy_file: NumPy's .npy format (version 1.0–3.0) for `funcvol eval`: an (N, 3) array of
// points in (float32 or float64, little-endian, C order), an (N,) float64 array of values out.
// What numpy.save writes and numpy.load reads; anything else (Fortran order, other types,
// big-endian, object arrays) is refused with the file and the reason.
#pragma once
#include <filesystem>
#include <span>
#include <vector>

#include "funcvol/core/vec3.h"

namespace funcvol {

std::vector<Vec3> read_npy_points(const std::filesystem::path& file);
// Written atomically (io/atomic_file.h); an existing file only when overwrite.
void write_npy_values(const std::filesystem::path& file, std::span<const double> values,
                      bool overwrite);

}  // namespace funcvol
