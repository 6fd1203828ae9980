// fit/residual_field: the points in bucket order, r and ∇r, and their upkeep (see the header).
#include "funcvol/fit/residual_field.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"

namespace funcvol {

namespace {

// The axes of a grid of `dims` if the positions are exactly that grid (x fastest, ascending
// coordinates per axis, each point's coordinates those of its indices); empty otherwise.
GridAxes grid_axes(std::span<const Vec3> x, std::array<int, 3> dims) {
  GridAxes g;
  const std::size_t nx = std::size_t(std::max(dims[0], 0)), ny = std::size_t(std::max(dims[1], 0)),
                    nz = std::size_t(std::max(dims[2], 0));
  if (nx * ny * nz == 0 || nx * ny * nz != x.size() || std::max({nx, ny, nz}) > 65535) return g;
  for (std::size_t i = 0; i < nx; ++i) g.axis[0].push_back(x[i].x);
  for (std::size_t j = 0; j < ny; ++j) g.axis[1].push_back(x[nx * j].y);
  for (std::size_t k = 0; k < nz; ++k) g.axis[2].push_back(x[nx * ny * k].z);
  for (const auto& ax : g.axis)
    for (std::size_t i = 1; i < ax.size(); ++i)
      if (!(ax[i] > ax[i - 1])) return {};
  // int, not bool: parallel_reduce keeps one result per block, and a vector<bool>'s packed bits
  // written by two threads at once would race.
  const int exact = parallel_reduce(
      x.size(), 1,
      [&](std::size_t b0, std::size_t b1) {
        for (std::size_t n = b0; n < b1; ++n) {
          const std::size_t i = n % nx, j = (n / nx) % ny, k = n / (nx * ny);
          if (x[n].x != g.axis[0][i] || x[n].y != g.axis[1][j] || x[n].z != g.axis[2][k]) return 0;
        }
        return 1;
      },
      [](int a, int b) { return a & b; });
  return exact ? g : GridAxes{};
}

}  // namespace

ResidualField::ResidualField(std::span<const Vec3> unit_positions, std::span<const double> targets,
                             std::span<const Vec3f> target_gradients, Norm norm, double cutoff,
                             std::array<int, 3> grid_dims)
    : cutoff_(cutoff) {
  build(unit_positions, targets, target_gradients, norm, grid_dims, nullptr, nullptr, nullptr);
}

ResidualField::ResidualField(std::vector<Vec3>&& unit_positions, std::vector<double>&& targets,
                             std::vector<Vec3f>&& target_gradients, Norm norm, double cutoff,
                             std::array<int, 3> grid_dims)
    : cutoff_(cutoff) {
  build(unit_positions, targets, target_gradients, norm, grid_dims, &unit_positions, &targets,
        &target_gradients);
}

void ResidualField::build(std::span<const Vec3> unit_positions, std::span<const double> targets,
                          std::span<const Vec3f> target_gradients, Norm norm,
                          std::array<int, 3> grid_dims, std::vector<Vec3>* own_positions,
                          std::vector<double>* own_targets, std::vector<Vec3f>* own_gradients) {
  const std::size_t n = unit_positions.size();
  if (targets.size() != n) throw Error("fitter: positions and values differ in count");
  const bool h1 = norm == Norm::H1;
  if (h1 && target_gradients.size() != n) throw Error("fitter: the H1 norm needs gradients");
  {
    std::vector<Vec3f> as_float(n);
    parallel_blocks(n, [&](std::size_t b0, std::size_t b1, std::size_t) {
      for (std::size_t i = b0; i < b1; ++i) as_float[i] = to_float(unit_positions[i]);
    });
    index_ = PointIndex(as_float, 8.0);
  }
  const auto& order = index_.order();
  grid_ = grid_axes(unit_positions, grid_dims);
  if (!grid_.empty()) {
    cell_.resize(n);
    const std::size_t nx = grid_.axis[0].size(), ny = grid_.axis[1].size();
    parallel_blocks(n, [&](std::size_t b0, std::size_t b1, std::size_t) {
      for (std::size_t k = b0; k < b1; ++k) {
        const std::size_t m = order[k];
        cell_[k] = {std::uint16_t(m % nx), std::uint16_t((m / nx) % ny),
                    std::uint16_t(m / (nx * ny))};
      }
    });
  }
  // Into bucket order, one array at a time; inputs handed over are freed as soon as copied, so
  // that a 25 M-point step never holds two copies of everything.
  auto permute = [&](auto& out, auto in, auto* own) {
    out.resize(n);
    parallel_blocks(n, [&](std::size_t b0, std::size_t b1, std::size_t) {
      for (std::size_t k = b0; k < b1; ++k) out[k] = in[order[k]];
    });
    if (own) std::decay_t<decltype(*own)>().swap(*own);
  };
  permute(x_, unit_positions, own_positions);
  permute(r_, targets, own_targets);
  if (h1)
    permute(gr_, target_gradients, own_gradients);
  else if (own_gradients)
    std::vector<Vec3f>().swap(*own_gradients);
  tracker_ = MaxTracker(index_.bucket_count());
  for (std::size_t b = 0; b < index_.bucket_count(); ++b) refresh_bucket(b);
}

void ResidualField::refresh_bucket(std::size_t b) {
  MaxTracker::Entry e;
  for (std::size_t k = index_.bucket_begin(b); k < index_.bucket_end(b); ++k) {
    double v = std::abs(r_[k]);
    if (v > e.value) e = {v, std::uint32_t(k)};
  }
  tracker_.set(b, e);
}

double ResidualField::residual_rms() const {
  double sum = parallel_reduce(
      r_.size(), 0.0,
      [&](std::size_t b0, std::size_t b1) {
        double s = 0;
        for (std::size_t k = b0; k < b1; ++k) s += r_[k] * r_[k];
        return s;
      },
      [](double a, double b) { return a + b; });
  return r_.empty() ? 0 : std::sqrt(sum / double(r_.size()));
}

void ResidualField::apply(const Gaussian& g, double sign) {
  const Term term{g, sign};
  apply(std::span<const Term>(&term, 1));
}

// The supports of a set of terms, the buckets their union reaches and one TermEval per term.
struct ResidualField::Pass {
  std::vector<Box3> supports;
  std::vector<std::size_t> buckets;
  std::size_t points = 0;  // in those buckets
  std::vector<TermEval> eval;
};

bool ResidualField::prepare(std::span<const Term> terms, Pass& pass) const {
  Box3 all;
  for (const Term& t : terms) {
    pass.supports.push_back(t.g.support(cutoff_));
    // A support that is not finite holds no point (as Box3::contains would say point by point).
    const Box3& b = pass.supports.back();
    if (!(std::isfinite(b.lo.x) && std::isfinite(b.lo.y) && std::isfinite(b.lo.z) &&
          std::isfinite(b.hi.x) && std::isfinite(b.hi.y) && std::isfinite(b.hi.z)))
      pass.supports.back() = Box3{};
    if (pass.supports.back().empty()) continue;
    all.expand(pass.supports.back().lo);
    all.expand(pass.supports.back().hi);
  }
  if (all.empty()) return false;
  index_.for_each_bucket(all, [&](std::size_t b) {
    pass.buckets.push_back(b);
    pass.points += index_.bucket_end(b) - index_.bucket_begin(b);
  });
  for (std::size_t t = 0; t < terms.size(); ++t)
    pass.eval.emplace_back(terms[t].g, terms[t].sign, pass.supports[t],
                           on_grid() ? &grid_ : nullptr);
  return true;
}

template <class Visit>
void ResidualField::visit(const Pass& pass, std::size_t i0, std::size_t i1, bool with_gradient,
                          Visit&& at) const {
  // Per bucket, the terms that reach its cell (a test per point only where a support's edge
  // crosses the cell); at each point reached, the terms in their order: r −= sign·φ(x),
  // ∇r −= sign·∇φ(x) (summed in double). at(k, r, ∇r) gets the new values and returns whether to
  // go on (false ends the pass).
  std::vector<PointIndex::Reach> active;
  for (std::size_t i = i0; i < i1; ++i) {
    const std::size_t b = pass.buckets[i];
    index_.reaching(b, pass.supports, active);
    if (active.empty()) continue;
    for (std::size_t k = index_.bucket_begin(b); k < index_.bucket_end(b); ++k) {
      const Vec3 x = x_[k];
      double r = r_[k];
      Vec3 gr = with_gradient ? to_double(gr_[k]) : Vec3{};
      bool reached = false;
      for (const auto& [t, test] : active) {
        if (test && !pass.supports[t].contains(x)) continue;
        const double v = pass.eval[t].value(x, on_grid() ? &cell_[k] : nullptr);
        r += v;
        if (with_gradient) gr = gr + pass.eval[t].gradient(x, v);
        reached = true;
      }
      if (reached && !at(k, r, gr)) return;
    }
  }
}

void ResidualField::apply(std::span<const Term> terms) {
  // One pass over the union of the supports (∇r stored as float once per point).
  Pass pass;
  if (!prepare(terms, pass)) return;
  const bool h1 = !gr_.empty();
  auto update = [&](std::size_t i0, std::size_t i1, std::size_t) {
    visit(pass, i0, i1, h1, [&](std::size_t k, double r, const Vec3& gr) {
      r_[k] = r;
      if (h1) gr_[k] = to_float(gr);
      return true;
    });
  };
  // Small supports are not worth waking threads for.
  if (pass.points > 20000)
    parallel_blocks(pass.buckets.size(), update, 64);
  else
    update(0, pass.buckets.size(), 0);
  for (std::size_t b : pass.buckets) refresh_bucket(b);
}

ResidualField::Trial ResidualField::trial(std::span<const Term> terms, double stop_at) const {
  Pass pass;
  if (!prepare(terms, pass)) return {};
  std::atomic<bool> stopped{false};  // some point reached stop_at: the other blocks may skip
  auto map = [&](std::size_t i0, std::size_t i1) {
    Trial t;
    if (stopped.load(std::memory_order_relaxed)) return t;
    visit(pass, i0, i1, false, [&](std::size_t k, double r, const Vec3&) {
      t.max_abs = std::max(t.max_abs, std::abs(r));
      t.sum_sq_change += r * r - r_[k] * r_[k];
      if (!(t.max_abs < stop_at)) {
        stopped.store(true, std::memory_order_relaxed);
        return false;
      }
      return true;
    });
    return t;
  };
  auto fold = [](Trial a, const Trial& b) {
    a.max_abs = std::max(a.max_abs, b.max_abs);
    a.sum_sq_change += b.sum_sq_change;
    return a;
  };
  // Blocks of 64 buckets whatever the size, so the sum runs in one order for any thread count.
  if (pass.points > 20000) return parallel_reduce(pass.buckets.size(), Trial{}, map, fold, 64);
  Trial t;
  for (std::size_t i0 = 0; i0 < pass.buckets.size() && t.max_abs < stop_at; i0 += 64)
    t = fold(t, map(i0, std::min(pass.buckets.size(), i0 + 64)));
  return t;
}

double ResidualField::gather(const Box3& window, std::vector<WindowPoint>& points) const {
  points.clear();
  double r_window_max = 0;
  index_.for_each_bucket(window, [&](std::size_t b) {
    for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q) {
      if (!window.contains(x_[q])) continue;
      points.push_back({x_[q], r_[q], gr_.empty() ? Vec3{} : to_double(gr_[q])});
      r_window_max = std::max(r_window_max, std::abs(r_[q]));
    }
  });
  return r_window_max;
}

double ResidualField::gather_union(const Box3& all, std::span<const Box3> boxes,
                                   std::span<const Gaussian* const> fn, std::size_t limit,
                                   std::vector<WindowPoint>& points) const {
  const bool h1 = !gr_.empty();
  points.clear();
  double t_max = 0;
  std::vector<Rot3> axes;  // rotation matrices once, not per point
  for (const Gaussian* g : fn) axes.push_back(g->axes());
  std::vector<std::size_t> buckets;
  index_.for_each_bucket(all, [&](std::size_t b) { buckets.push_back(b); });
  auto reaching = [&](std::size_t b, std::vector<PointIndex::Reach>& out) {
    index_.reaching(b, boxes, out);
  };
  auto inside = [&](const Vec3& x, const std::vector<PointIndex::Reach>& reach) {
    for (const auto& [s, test] : reach)
      if (!test || boxes[s].contains(x)) return true;
    return false;
  };
  // Pass 1: the points inside some support, counted per bucket. Exactly: a stride from an upper
  // bound (all points of the cells reached) thinned windows that would fit whole (tornado
  // t = 0: 412 → 438 functions).
  std::vector<std::size_t> offset(buckets.size() + 1, 0);
  parallel_blocks(
      buckets.size(),
      [&](std::size_t i0, std::size_t i1, std::size_t) {
        std::vector<PointIndex::Reach> reach;
        for (std::size_t i = i0; i < i1; ++i) {
          const std::size_t b = buckets[i];
          reaching(b, reach);
          std::size_t c = 0;
          if (!reach.empty())
            for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q)
              c += inside(x_[q], reach);
          offset[i + 1] = c;
        }
      },
      1024);
  for (std::size_t i = 0; i < buckets.size(); ++i) offset[i + 1] += offset[i];
  const std::size_t count = offset.back();
  const std::size_t stride = limit == 0 || count <= limit ? 1 : (count + limit - 1) / limit;
  // Pass 2: every stride-th of them (the inside point numbered n goes to n / stride).
  points.resize((count + stride - 1) / stride);
  std::vector<double> block_max((buckets.size() + 1023) / 1024, 0.0);
  parallel_blocks(
      buckets.size(),
      [&](std::size_t i0, std::size_t i1, std::size_t bi) {
        std::vector<PointIndex::Reach> reach;
        double m = 0;
        for (std::size_t i = i0; i < i1; ++i) {
          if (offset[i + 1] == offset[i]) continue;
          const std::size_t b = buckets[i];
          reaching(b, reach);
          std::size_t n = offset[i];
          for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q) {
            const Vec3 x = x_[q];
            if (!inside(x, reach)) continue;
            if (n++ % stride != 0) continue;
            WindowPoint w{x, r_[q], h1 ? to_double(gr_[q]) : Vec3{}};
            for (const auto& [s, test] : reach) {
              if (test && !boxes[s].contains(x)) continue;
              const double v = fn[s]->value(x, axes[s]);
              w.r += v;
              if (h1) w.grad_r = w.grad_r + fn[s]->gradient_from_value(x, v, axes[s]);
            }
            points[(n - 1) / stride] = w;
            m = std::max(m, std::abs(w.r));
          }
        }
        block_max[bi] = m;
      },
      1024);
  for (double m : block_max) t_max = std::max(t_max, m);
  return t_max;
}

ResidualField::Saved ResidualField::save(const Box3& box) const {
  Saved s;
  const bool h1 = !gr_.empty();
  index_.for_each_bucket(box, [&](std::size_t b) {
    s.buckets.push_back(b);
    for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q) {
      s.r.push_back(r_[q]);
      if (h1) s.gradient.push_back(gr_[q]);
    }
  });
  return s;
}

double ResidualField::max_abs(const Saved& saved) const {
  double worst = 0;
  for (std::size_t b : saved.buckets)
    for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q)
      worst = std::max(worst, std::abs(r_[q]));
  return worst;
}

void ResidualField::restore(const Saved& saved) {
  const bool h1 = !gr_.empty();
  std::size_t i = 0;
  for (std::size_t b : saved.buckets) {
    for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q, ++i) {
      r_[q] = saved.r[i];
      if (h1) gr_[q] = saved.gradient[i];
    }
    refresh_bucket(b);
  }
}

}  // namespace funcvol
