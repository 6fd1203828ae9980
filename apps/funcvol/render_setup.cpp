#include "render_setup.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "commands.h"
#include "funcvol/core/error.h"
#include "funcvol/io/container.h"
#include "funcvol/io/paraview_preset.h"
#include "funcvol/io/step_cursor.h"

namespace funcvol::cli {

void add_render_options(CLI::App* sub, RenderArgs& a, bool with_method) {
  sub->add_option("--backend", a.backend, "cpu (the reference renderer) or gl")
      ->capture_default_str();
  if (with_method)
    sub->add_option("--method", a.method, "raycast or slice (view-aligned slices)")
        ->check(CLI::IsMember(choices<RenderMethod>()))
        ->capture_default_str();
  sub->add_option("--hierarchy", a.hierarchy,
                  "bsp (paper §4.1), octree, or none (global: every function at every sample)")
      ->check(CLI::IsMember([] {
        auto names = choices<HierarchyType>();
        names.push_back("none");
        return names;
      }()))
      ->capture_default_str();
  sub->add_option("--size", a.size, "image width and height in pixels")
      ->check(CLI::Range(1, 16384))
      ->capture_default_str();
  sub->add_option("--samples", a.samples, "ray samples along the box diagonal, or number of slices")
      ->check(CLI::Range(1, 65536))
      ->capture_default_str();
  sub->add_option("--tf", a.tf,
                  "transfer function: auto (placed by the step's values: clear up to the "
                  "median, rising through the 90th and 99th percentiles), tornado, grayscale, "
                  "cool-warm, viridis, magma, or a ParaView colormap preset FILE.json")
      ->capture_default_str();
  sub->add_option("--range", a.range,
                  "value range LO HI the transfer function spans "
                  "(default: the encoded range of the steps drawn)")
      ->expected(2);
  sub->add_option("--azimuth", a.azimuth, "camera azimuth around the z axis, degrees")
      ->capture_default_str();
  sub->add_option("--elevation", a.elevation, "camera elevation, degrees (-90, 90)")
      ->capture_default_str();
  sub->add_option("--distance", a.distance,
                  "camera distance from the box centre, world units (default: frames the box)");
  sub->add_option("--fov", a.fov, "vertical field of view, degrees")->capture_default_str();
  sub->add_option("--cache-size", a.cache_size,
                  "P-frame cache grid points along the longest side (default: the input's "
                  "grid, else 128)")
      ->check(CLI::Range(2, 1024));
  sub->add_flag("--no-cache", a.no_cache,
                "evaluate P-frames from all their frames instead of the f(t-1) cache");
  sub->add_flag("--no-jitter", a.no_jitter,
                "sample every ray at the same distances (ray casting) or planes (slicing) — "
                "shows as bands on thin layers; the default shifts each pixel's samples by its "
                "own fraction of a step");
  sub->add_option("--termination", a.termination, "early ray termination opacity (>= 1: off)")
      ->capture_default_str();
  sub->add_option("--max-per-cell", a.max_per_cell, "hierarchy M_max")->capture_default_str();
  sub->add_option("--max-level", a.max_level, "hierarchy L_max (index grid 2^L per side)")
      ->capture_default_str();
}

void check_render_args(const RenderArgs& a) {
  if (a.backend != "cpu" && a.backend != "gl")
    throw Error("--backend " + a.backend + ": unknown backend (cpu or gl)");
  if (!a.range.empty() && !(a.range[1] > a.range[0]))
    throw Error(fmt::format("--range {:g} {:g}: LO must be below HI", a.range[0], a.range[1]));
  render_options(a).validate();
  // The image in float RGB, its 8-bit copy, and the renderer's per-pixel rays: ~48 bytes a pixel.
  a.memory.require(checked_mul(std::uint64_t(a.size) * std::uint64_t(a.size), 48),
                   fmt::format("a {0}×{0} image", a.size));
  step_field_options(a).validate();
  Camera c;
  c.azimuth = a.azimuth;
  c.elevation = a.elevation;
  c.fov_y = a.fov;
  if (a.distance) c.distance = *a.distance;
  c.validate();
}

RenderOptions render_options(const RenderArgs& a) {
  RenderOptions o;
  o.width = o.height = a.size;
  o.samples = a.samples;
  o.method = parse_render_method(a.method);
  o.termination_opacity = a.termination;
  o.jitter = !a.no_jitter;
  return o;
}

StepFieldOptions step_field_options(const RenderArgs& a) {
  StepFieldOptions o;
  if (a.hierarchy == "none")
    o.hierarchy = std::nullopt;
  else
    o.hierarchy = parse_hierarchy_type(a.hierarchy);
  o.max_per_cell = a.max_per_cell;
  o.max_level = a.max_level;
  o.use_cache = !a.no_cache;
  o.cache.resolution = a.cache_size;
  o.cache.memory = a.memory;
  return o;
}

Scene make_scene(const RenderArgs& a, const Sequence& sequence, std::size_t first,
                 std::size_t last) {
  const SequenceInfo& info = sequence.info;
  std::array<double, 2> range = value_range(sequence, first, last);
  Scene scene;
  scene.camera =
      Camera::framing(info.domain.view_box(info.world_bounds), a.azimuth, a.elevation, a.fov);
  if (a.distance) scene.camera.distance = *a.distance;
  scene.camera.validate();
  if (!a.range.empty()) range = {a.range[0], a.range[1]};
  if (!(range[1] > range[0])) range[1] = range[0] + 1;  // a constant field: any range shows it
  if (a.tf == "auto") {
    const std::vector<double> values = sequence.evaluate_grid(
        first, proportional_grid(info.world_bounds, info.domain, 32), a.memory);
    scene.transfer_function = TransferFunction::from_distribution(values, range[0], range[1]);
  } else {
    scene.transfer_function = transfer_function_from_argument(a.tf, range[0], range[1]);
  }
  return scene;
}

Sequence read_steps(const std::string& file, std::size_t first, std::size_t last) {
  StepCursor cursor(file);
  cursor.advance(last, std::min(first, last));
  return cursor.release();
}

std::array<double, 2> value_range(const Sequence& sequence, std::size_t first, std::size_t last) {
  std::array<double, 2> r = encoded_value_range(sequence, first);
  for (std::size_t t = first; t <= last; ++t) {
    const auto s = encoded_value_range(sequence, t);
    r = {std::min(r[0], s[0]), std::max(r[1], s[1])};
  }
  return r;
}

}  // namespace funcvol::cli
