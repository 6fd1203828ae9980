#include "funcvol/data/gradients.h"

#include <Eigen/Dense>
#include <nanoflann.hpp>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"

namespace funcvol {

namespace {

void grid_gradients(Samples& s, const Grid& g, int threads) {
  const auto& v = s.values;
  s.gradients.assign(v.size(), Vec3f{});
  const int n[3] = {g.dims[0], g.dims[1], g.dims[2]};
  const std::size_t stride[3] = {1, std::size_t(n[0]), std::size_t(n[0]) * n[1]};
  parallel_blocks(
      std::size_t(n[2]),
      [&](std::size_t k0, std::size_t k1, std::size_t) {
        for (int k = int(k0); k < int(k1); ++k)
          for (int j = 0; j < n[1]; ++j)
            for (int i = 0; i < n[0]; ++i) {
              const int ijk[3] = {i, j, k};
              const std::size_t c = g.index(i, j, k);
              Vec3f grad;
              for (int a = 0; a < 3; ++a) {
                if (n[a] < 2) continue;
                // Central difference inside, one-sided at the faces.
                std::size_t lo = ijk[a] > 0 ? c - stride[a] : c;
                std::size_t hi = ijk[a] < n[a] - 1 ? c + stride[a] : c;
                double steps = (ijk[a] > 0) + (ijk[a] < n[a] - 1);
                grad[a] =
                    static_cast<float>((double(v[hi]) - double(v[lo])) / (steps * g.spacing[a]));
              }
              s.gradients[c] = grad;
            }
      },
      1, threads);
}

// The points in weighted coordinates (x ⊙ weight), computed as the tree asks: no copy of 10^8
// positions for the weights.
struct CloudAdaptor {
  const std::vector<Vec3>& points;
  Vec3 weight;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return points[i][int(dim)] * weight[int(dim)];
  }
  Vec3 at(std::size_t i) const { return hadamard(points[i], weight); }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                        CloudAdaptor, 3, std::uint32_t>;

void scattered_gradients(Samples& s, int k_requested, int threads, Vec3 axis_scale) {
  // Neighbours and planes in weighted coordinates; ∂/∂x_a = w_a · ∂/∂(w_a x_a).
  const std::size_t n = s.points->positions.size();
  s.gradients.assign(n, Vec3f{});
  if (n < 4) return;  // too few points for a plane: gradients stay zero
  const std::size_t k = std::min<std::size_t>(std::max(k_requested, 4) + 1, n);
  const CloudAdaptor cloud{s.points->positions, axis_scale};
  KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  parallel_blocks(
      n,
      [&](std::size_t b0, std::size_t b1, std::size_t) {
        std::vector<std::uint32_t> idx(k);
        std::vector<double> dist2(k);
        for (std::size_t i = b0; i < b1; ++i) {
          const Vec3 c = cloud.at(i);
          const double q[3] = {c.x, c.y, c.z};
          const std::size_t found = tree.knnSearch(q, k, idx.data(), dist2.data());
          // Weighted least squares for v(x) ≈ c + g·(x − x_i); weights fall with distance so that
          // the plane is local, normalised by the k-th distance so the fit is scale free.
          const double h2 = std::max<double>(dist2[found - 1], 1e-30);
          Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
          Eigen::Vector4d atb = Eigen::Vector4d::Zero();
          for (std::size_t m = 0; m < found; ++m) {
            const Vec3 p = cloud.at(idx[m]);
            Eigen::Vector4d row(1.0, p.x - q[0], p.y - q[1], p.z - q[2]);
            const double w = 1.0 / (1.0 + dist2[m] / h2);
            ata += w * row * row.transpose();
            atb += w * row * double(s.values[idx[m]]);
          }
          Eigen::Vector4d sol = ata.ldlt().solve(atb);
          if (!sol.allFinite()) sol.setZero();  // degenerate neighbourhood (coplanar points)
          s.gradients[i] = {float(sol[1] * axis_scale.x), float(sol[2] * axis_scale.y),
                            float(sol[3] * axis_scale.z)};
        }
      },
      1024, threads);
}

}  // namespace

void estimate_gradients(Samples& samples, const GradientOptions& options) {
  if (!samples.points) throw Error(samples.source + ": no points");
  if (samples.points->grid && samples.points->grid->point_count() == samples.values.size())
    grid_gradients(samples, *samples.points->grid, options.threads);
  else
    scattered_gradients(samples, options.neighbours, options.threads, options.axis_scale);
}

}  // namespace funcvol
