// io/natural_order: the order a person expects for numbered file names ("out_2" before
// "out_10"), used wherever a series is built from a listing or a glob. Runs of digits compare
// by value, everything else byte by byte; ties fall back to plain string order so the order is
// total ("t_01" vs "t_1").
#pragma once
#include <filesystem>
#include <string_view>
#include <vector>

namespace funcvol {

bool natural_less(std::string_view a, std::string_view b);
// Sorts paths by natural order of their full string.
void natural_sort(std::vector<std::filesystem::path>& paths);

}  // namespace funcvol
