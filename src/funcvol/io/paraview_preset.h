// io/paraview_preset: transfer functions in ParaView's colormap-preset JSON (what "Save as preset"
// and the presets manager export), read and written. Every number is checked before use; a
// problem is one Error line naming the file.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "funcvol/render/transfer_function.h"

namespace funcvol {

// A JSON array of objects with "Name", "RGBPoints" [x, r, g, b, …] and optional "Points"
// [x, α, midpoint, sharpness, …] (midpoint and sharpness are ignored: linear in between).
// Positions are rescaled from the RGBPoints' own [x_first, x_last] to [lo, hi], as ParaView does
// when it applies a preset to data. Without "Points" the opacity is
// TransferFunction::default_opacity(). `name` picks a preset by "Name"; empty takes the first.
// Colours are interpolated in RGB (ParaView's Diverging/Lab colour spaces are not reproduced).
// Throws Error "FILE: problem" for anything it cannot use.
TransferFunction load_paraview_preset(const std::filesystem::path& file, double lo, double hi,
                                      std::string_view name = {});
// Writes `tf` as a one-preset ParaView colormap file that load_paraview_preset (and ParaView)
// reads back: "RGBPoints" and "Points" in data values over [lo, hi]. Colour points are given ends
// at lo and hi (the end colours held, as they are here), because a reader stretches the
// RGBPoints' own span onto the data range. Atomic; throws Error "FILE: problem", or when FILE
// exists and !overwrite.
void save_paraview_preset(const TransferFunction& tf, const std::filesystem::path& file,
                          bool overwrite = true);
// A --tf argument: a preset name (TransferFunction::preset), or a path ending in .json.
TransferFunction transfer_function_from_argument(const std::string& argument, double lo, double hi);

}  // namespace funcvol
