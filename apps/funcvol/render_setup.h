// What `render`, `view` and bench/bench_render share: the command-line options that describe a
// picture (camera, transfer function, method, hierarchy, cache) and how they become the library's
// Scene, RenderOptions and StepFieldOptions. Checked before any work, so a bad option fails
// before anything is read or written.
#pragma once
#include <CLI/CLI.hpp>
#include <array>
#include <optional>
#include <string>

#include "funcvol/codec/sequence.h"
#include "funcvol/core/size_limits.h"
#include "funcvol/render/cpu/cpu_renderer.h"
#include "funcvol/render/scene.h"
#include "funcvol/render/step_field.h"

namespace funcvol::cli {

struct RenderArgs {
  std::string backend = "cpu";
  std::string method = "raycast";
  std::string hierarchy = "bsp";
  int size = 600;
  int samples = 256;
  std::string tf = "auto";
  std::vector<double> range;  // LO HI, empty: the encoded range
  double azimuth = 30, elevation = 20, fov = 30;
  std::optional<double> distance;
  int cache_size = 0;
  bool no_cache = false;
  bool no_jitter = false;
  double termination = 0.99;
  int max_per_cell = HierarchyOptions{}.max_per_cell;
  int max_level = HierarchyOptions{}.max_level;
  MemoryBudget memory;  // --max-memory (Globals), for the image and the P-frame cache
};

// --backend … --max-level on `sub`; `with_method` adds --method (bench_render runs them all).
void add_render_options(CLI::App* sub, RenderArgs& args, bool with_method);
// Refuses "gl" (not built yet) and anything else but "cpu"; checks the numbers.
void check_render_args(const RenderArgs& args);

RenderOptions render_options(const RenderArgs& args);
StepFieldOptions step_field_options(const RenderArgs& args);
// Camera framing the data box (unless --distance), transfer function over --range or the
// encoded range of steps [first, last] (value_range); --tf auto places it by step first's values
// on a lattice of 32 points along the longest side (TransferFunction::from_distribution).
Scene make_scene(const RenderArgs& args, const Sequence& sequence, std::size_t first,
                 std::size_t last);
// Frames 0..last of FILE with the functions every step of [first, last] needs (frames before the
// I-frame of `first` keep none). Throws Error naming the file when a step is out of range.
Sequence read_steps(const std::string& file, std::size_t first, std::size_t last);
// The encoded value range over the I-frames of steps [first, last] (one colour scale for a run).
std::array<double, 2> value_range(const Sequence& sequence, std::size_t first, std::size_t last);

}  // namespace funcvol::cli
