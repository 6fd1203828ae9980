#include "funcvol/render/pframe_cache.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "funcvol/codec/function_list.h"
#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"

namespace funcvol {

void PFrameCacheOptions::validate() const {
  if (resolution != 0 && (resolution < 2 || resolution > 1024))
    throw OptionError("resolution", std::to_string(resolution) +
                                        " out of range (0 for the input's grid, or 2..1024)");
}

std::string CacheUpdate::brief() const {
  const char* what[] = {"not needed (I-frame)", "reused", "extended", "rebuilt"};
  if (kind == Kind::NotNeeded || kind == Kind::Reused) return what[int(kind)];
  return fmt::format("{}: {} frame{}, {} functions, {:.3f} s", what[int(kind)], frames_added,
                     frames_added == 1 ? "" : "s", functions_added, seconds);
}

PFrameCache::PFrameCache(PFrameCacheOptions options) : options_(options) { options_.validate(); }

void PFrameCache::lay_out(const SequenceInfo& info) {
  if (options_.resolution == 0 && !info.grids.empty()) {
    world_ = info.grids.front();
  } else {
    const int n =
        options_.resolution > 0 ? options_.resolution : PFrameCacheOptions::kDefaultResolution;
    if (info.world_bounds.empty()) throw Error("P-frame cache: the file's data box is empty");
    world_ = proportional_grid(info.world_bounds, info.domain, n);
  }
  for (int a = 0; a < 3; ++a)
    if (world_.dims[a] < 2) world_.dims[a] = 2;  // trilinear needs two nodes per axis
  options_.memory.require(checked_mul(grid_node_count(world_.dims, "P-frame cache grid"), 12),
                          "the P-frame cache's " + std::to_string(world_.dims[0]) + "×" +
                              std::to_string(world_.dims[1]) + "×" +
                              std::to_string(world_.dims[2]) + " grid");
  auto grid = std::make_shared<ValueGrid>();
  grid->dims = world_.dims;
  grid->origin = info.domain.unit_from_world(world_.origin);
  grid->spacing = (1.0 / info.domain.scale) * hadamard(world_.spacing, info.domain.axis_scale);
  grid->values.assign(grid->size(), 0.0f);
  grid_ = std::move(grid);
  sum_.assign(grid_->size(), 0.0);
}

std::size_t PFrameCache::add_frame(const Sequence& sequence, std::size_t frame) {
  const Frame& f = sequence.frames[frame];
  // An update frame changes f(t − 1)'s functions: subtract the old ones, add the new.
  const std::vector<Gaussian> functions =
      f.mode == Mode::Update
          ? list_difference(sequence.functions_for(frame - 1), f, sequence.quant_rules(),
                            "step " + std::to_string(frame))
          : f.functions;
  const double cutoff = sequence.info.settings.cutoff;
  const ValueGrid& g = *grid_;
  struct Range {
    int lo[3], hi[3];
  };
  std::vector<Range> ranges(functions.size());
  std::vector<Box3> supports(functions.size());
  for (std::size_t j = 0; j < functions.size(); ++j) {
    supports[j] = functions[j].support(cutoff);
    Range& r = ranges[j];
    for (int a = 0; a < 3; ++a) {
      if (supports[j].empty()) {
        r.lo[a] = 1;
        r.hi[a] = 0;
        continue;
      }
      r.lo[a] = std::max(0, int(std::ceil((supports[j].lo[a] - g.origin[a]) / g.spacing[a])));
      r.hi[a] = std::min(g.dims[a] - 1,
                         int(std::floor((supports[j].hi[a] - g.origin[a]) / g.spacing[a])));
    }
  }
  // Splat each function over the nodes inside its support (as Sequence::evaluate_grid); z-slabs
  // in parallel, so every node adds its functions in frame order whatever the thread count.
  parallel_blocks(
      std::size_t(g.dims[2]),
      [&](std::size_t k0, std::size_t k1, std::size_t) {
        for (std::size_t j = 0; j < functions.size(); ++j) {
          const Range& r = ranges[j];
          for (int k = std::max(r.lo[2], int(k0)); k <= std::min(r.hi[2], int(k1) - 1); ++k)
            for (int jj = r.lo[1]; jj <= r.hi[1]; ++jj)
              for (int i = r.lo[0]; i <= r.hi[0]; ++i) {
                const Vec3 u = g.position(i, jj, k);
                if (!supports[j].contains(u)) continue;  // round-off at the support's faces
                sum_[g.index(i, jj, k)] += functions[j].value(u);
              }
        }
      },
      1);
  return functions.size();
}

CacheUpdate PFrameCache::prepare(const Sequence& sequence, std::size_t t) {
  const std::size_t i = sequence.iframe_of(t);  // throws on a bad t
  CacheUpdate update;
  if (sequence.frames[t].type == FrameType::I) return update;
  const auto start = std::chrono::steady_clock::now();
  const std::size_t need = t - 1;  // f(t − 1): frames [i, t − 1]
  if (iframe_ == i && through_ && *through_ == need) {
    update.kind = CacheUpdate::Kind::Reused;
    return update;
  }
  if (!grid_) lay_out(sequence.info);
  // Someone still draws with the old snapshot: work on a copy of it.
  if (grid_.use_count() > 1) grid_ = std::make_shared<ValueGrid>(*grid_);
  std::size_t first = i;
  if (iframe_ == i && through_ && *through_ < need) {
    update.kind = CacheUpdate::Kind::Extended;
    first = *through_ + 1;
  } else {
    update.kind = CacheUpdate::Kind::Rebuilt;
    std::fill(sum_.begin(), sum_.end(), 0.0);
  }
  const Frame& base = sequence.frames[i];
  for (std::size_t f = first; f <= need; ++f) {
    update.functions_added += add_frame(sequence, f);
    ++update.frames_added;
  }
  // decode_points' form: offset + scale · Σ φ, in the I-frame's normalisation (codec/frame.h).
  for (std::size_t n = 0; n < sum_.size(); ++n)
    grid_->values[n] = float(base.offset + base.scale * sum_[n]);
  iframe_ = i;
  through_ = need;
  update.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return update;
}

}  // namespace funcvol
