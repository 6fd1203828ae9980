// fit/residual_field: the residual r = Y − Σ λ_j φ_j (and ∇r for the H1 cost, paper Eq. 8) at
// every input point, kept up to date as functions come and go. Owns the points in PointIndex
// bucket order (the input permutation), the check that they are a grid (then updates are
// separable, fit/term_eval.h) and the MaxTracker of the largest |r| (paper §3.3: insert where the
// error is largest). An update touches only the points inside the changed functions' supports
// (truncated sum, core/gaussian.h); nothing here scans all N points except residual_rms() and
// construction. Knows nothing of how functions are chosen or fitted.
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "funcvol/core/encoding.h"
#include "funcvol/core/gaussian.h"
#include "funcvol/fit/gaussian_cost.h"
#include "funcvol/fit/max_tracker.h"
#include "funcvol/fit/point_index.h"
#include "funcvol/fit/term_eval.h"

namespace funcvol {

class ResidualField {
 public:
  // unit_positions: points in unit coordinates; targets: normalised values Y (the initial r);
  // target_gradients: ∇Y in unit coordinates (kept only for Norm::H1, where they are required).
  // grid_dims: when the points are a grid of these dimensions in input order (x fastest), the
  // layout is checked point by point and used if it holds. {0, 0, 0}: scattered points.
  // cutoff: a function's support is where |φ| ≥ cutoff (the truncated sum).
  ResidualField(std::span<const Vec3> unit_positions, std::span<const double> targets,
                std::span<const Vec3f> target_gradients, Norm norm, double cutoff,
                std::array<int, 3> grid_dims = {0, 0, 0});
  // The same, taking over the inputs: each is freed as soon as it is copied into bucket order.
  ResidualField(std::vector<Vec3>&& unit_positions, std::vector<double>&& targets,
                std::vector<Vec3f>&& target_gradients, Norm norm, double cutoff,
                std::array<int, 3> grid_dims = {0, 0, 0});

  std::size_t size() const { return r_.size(); }
  bool h1() const { return !gr_.empty(); }
  bool on_grid() const { return !grid_.empty(); }
  double cutoff() const { return cutoff_; }
  const PointIndex& index() const { return index_; }
  // Bucket order throughout.
  std::span<const Vec3> positions() const { return x_; }
  std::span<const double> residual() const { return r_; }
  std::span<const Vec3f> gradients() const { return gr_; }  // empty unless h1()
  const GridAxes* grid() const { return on_grid() ? &grid_ : nullptr; }
  // Point k's grid indices (null unless on_grid()).
  const GridCell* cell(std::size_t k) const { return on_grid() ? &cell_[k] : nullptr; }

  // The point of largest |r| and that value (MaxTracker).
  MaxTracker::Entry top() const { return tracker_.top(); }
  double residual_max() const { return tracker_.top().value; }
  // Root mean square of r over all points (one pass, deterministic for any thread count).
  double residual_rms() const;

  // r −= φ over φ's support.
  void add(const Gaussian& g) { apply(g, 1.0); }
  // r −= sign·φ (and ∇r −= sign·∇φ) over φ's support.
  void apply(const Gaussian& g, double sign);
  struct Term {
    Gaussian g;
    double sign;
  };
  // All terms in one pass over the union of their supports (same result as one by one: at each
  // point the terms are applied in their order).
  void apply(std::span<const Term> terms);
  // What apply(terms) would make of the points the terms reach, without changing anything (the
  // same arithmetic, so the values are those apply would store): their largest |r| and how much
  // Σ r² over them would change. Stops early once some |r| would reach stop_at: then max_abs ≥
  // stop_at and sum_sq_change is partial (which points were seen depends on the threads).
  struct Trial {
    double max_abs = 0;
    double sum_sq_change = 0;
  };
  Trial trial(std::span<const Term> terms,
              double stop_at = std::numeric_limits<double>::infinity()) const;

  // The points inside `window` with their r and ∇r, in bucket order, into points (cleared first);
  // returns their max |r|. The single-function LM's window.
  double gather(const Box3& window, std::vector<WindowPoint>& points) const;
  // The points inside any of boxes[s], with r and ∇r plus the contributions λφ of fns[s] of every
  // box holding the point (r as if those functions were taken out); every stride-th of them in
  // bucket order, stride chosen so that at most `limit` remain (0: all). `all` is the union of the
  // boxes. Counted exactly before anything is evaluated. Returns the max |r| gathered. The joint
  // refinement's window.
  double gather_union(const Box3& all, std::span<const Box3> boxes,
                      std::span<const Gaussian* const> fns, std::size_t limit,
                      std::vector<WindowPoint>& points) const;

  // r and ∇r of every point in the buckets overlapping a box, to put back exactly.
  struct Saved {
    std::vector<std::size_t> buckets;
    std::vector<double> r;
    std::vector<Vec3f> gradient;
  };
  Saved save(const Box3& box) const;
  // max |r| now over the saved points.
  double max_abs(const Saved& saved) const;
  void restore(const Saved& saved);

 private:
  void build(std::span<const Vec3> unit_positions, std::span<const double> targets,
             std::span<const Vec3f> target_gradients, Norm norm, std::array<int, 3> grid_dims,
             std::vector<Vec3>* own_positions, std::vector<double>* own_targets,
             std::vector<Vec3f>* own_gradients);
  void refresh_bucket(std::size_t bucket);
  struct Pass;
  bool prepare(std::span<const Term> terms, Pass& pass) const;  // false: no term reaches a point
  template <class Visit>
  void visit(const Pass& pass, std::size_t i0, std::size_t i1, bool with_gradient,
             Visit&& at) const;

  double cutoff_;
  PointIndex index_;
  std::vector<Vec3> x_;    // unit positions, bucket order
  std::vector<double> r_;  // residual r = target − Σφ, bucket order
  std::vector<Vec3f> gr_;  // ∇r (H1 only)
  MaxTracker tracker_;
  GridAxes grid_;               // empty unless the points are a checked grid
  std::vector<GridCell> cell_;  // grid indices, bucket order (on_grid() only)
};

}  // namespace funcvol
