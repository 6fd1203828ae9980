#include "funcvol/render/render_options.h"

#include <fmt/format.h>

#include "funcvol/core/error.h"

namespace funcvol {

RenderMethod parse_render_method(std::string_view name) {
  return parse_choice<RenderMethod>(name, "render method");
}

void RenderOptions::validate() const {
  if (width < 1 || width > 16384 || height < 1 || height > 16384)
    throw OptionError("width",
                      fmt::format("and height {}×{} out of range (1..16384)", width, height));
  if (samples < 1 || samples > 65536)
    throw OptionError("samples", fmt::format("{} out of range (1..65536)", samples));
  if (!(termination_opacity > 0))
    throw OptionError("termination_opacity", "must be positive (≥ 1 disables early termination)");
  if (threads < 0) throw OptionError("threads", "must be ≥ 0");
}

std::string RenderStats::brief() const {
  return fmt::format(
      "rays={} samples={} skipped={} culled={} support_tests={} terminated={} s={:.4f}", rays,
      samples, skipped, culled, support_tests, terminated, seconds);
}

}  // namespace funcvol
