// spatial/function_grid: a uniform grid of cells over function supports, each cell listing (in
// function order) the functions whose support box overlaps it. Evaluating a point then costs the
// functions of one cell instead of all M. A simple stand-in for the BSP tree/octree of paper
// §4.1 (issue "Spatial hierarchy"); the sum, and its order, equal brute-force evaluation.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "funcvol/core/gaussian.h"

namespace funcvol {

class FunctionGrid {
 public:
  // cells_per_axis ≤ 0 picks one from the number of functions.
  FunctionGrid(std::span<const Gaussian> functions, double cutoff, int cells_per_axis = 0);
  // Truncated sum Σ φ_j(x) in unit coordinates (paper Eq. 1), functions in their given order.
  double evaluate(Vec3 unit) const;
  std::size_t stored() const { return list_.size(); }  // functions stored, with duplicates

 private:
  std::vector<Gaussian> functions_;
  std::vector<Box3> supports_;
  Box3 bounds_;
  int n_ = 1;
  std::array<double, 3> size_{1, 1, 1};
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> list_;
};

}  // namespace funcvol
