// io/point_files: the point and value files of `funcvol eval` — N×3 float32 (.f32), an (N, 3)
// .npy, CSV with columns x, y, z (read by the series reader `encode` uses: header names in any
// order, quotes, # comments) or a VTK file's points in; N float32 (.f32), N float64 (.npy) or CSV
// x,y,z,value out — and a text file writer. Writes are atomic; errors name the file and the line.
#pragma once
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "funcvol/core/vec3.h"

namespace funcvol {

std::vector<Vec3> read_points(const std::filesystem::path& file);
void write_point_values(const std::filesystem::path& file, std::span<const Vec3> points,
                        std::span<const double> values, bool overwrite);
void write_text_file(const std::filesystem::path& file, const std::string& text, bool overwrite);

}  // namespace funcvol
