#include "funcvol/fit/joint_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "funcvol/core/parallel.h"

namespace funcvol {
namespace {

// Points per block of the normal-equation sums: large, because waking threads for a few hundred
// points costs more than it saves (measured: 3x slower with 2 threads at 256).
constexpr std::size_t kBlock = 2048;

struct Normal {
  std::vector<double> a;  // n × n, upper blocks only until mirrored
  std::vector<double> g;  // n
  double cost = 0;
};

class Problem {
 public:
  // rotations[j]: function j's fixed orientation (identity: axis-aligned). A rotated function's
  // parameters are in its own axes: θ = (λ, ν = Rᵀμ, σ), evaluated at y = Rᵀx.
  Problem(std::span<const WindowPoint> points, std::span<const GaussianBounds> bounds, bool h1,
          double w, double cutoff, std::vector<Rot3> rotations, std::vector<char> rotated)
      : points_(points),
        bounds_(bounds),
        rows_(h1 ? 4 : 1),
        w_(w),
        m_(int(bounds.size())),
        cutoff_(cutoff),
        rotations_(std::move(rotations)),
        rotated_(std::move(rotated)) {}

  int size() const { return 7 * m_; }

  // θ and dθ/dp of every function from p.
  void natural(const double* p, std::vector<double>& theta, std::vector<double>& dtheta) const {
    theta.resize(7 * m_);
    dtheta.resize(7 * m_);
    for (int j = 0; j < m_; ++j) bounds_[j].natural(p + 7 * j, &theta[7 * j], &dtheta[7 * j]);
  }

  // ½ Σ residual²; with `normal`, also JᵀJ (upper blocks) and Jᵀr.
  double evaluate(const double* p, Normal* normal) const {
    std::vector<double> theta, dtheta;
    natural(p, theta, dtheta);
    // φ_f is left out where |φ_f| < cutoff, i.e. Σ d² > 2 ln(|λ|/cutoff).
    std::vector<double> reach(m_);
    for (int f = 0; f < m_; ++f)
      reach[f] = 2.0 * std::log(std::max(std::abs(theta[7 * f]) / cutoff_, 1.0));
    const int n = size();
    const std::size_t count = points_.size();
    const std::size_t blocks = (count + kBlock - 1) / kBlock;
    std::vector<Normal> partial(blocks);
    parallel_blocks(
        count,
        [&](std::size_t b0, std::size_t b1, std::size_t bi) {
          Normal& out = partial[bi];
          if (normal) {
            out.a.assign(std::size_t(n) * n, 0.0);
            out.g.assign(n, 0.0);
          }
          std::vector<int> active;
          std::vector<double> jb(std::size_t(m_) * 28);
          double r[4], j[28];
          for (std::size_t i = b0; i < b1; ++i) {
            const WindowPoint& q = points_[i];
            WindowPoint zero{q.x, 0.0, {}};
            double res[4] = {-q.r, -q.grad_r.x, -q.grad_r.y, -q.grad_r.z};
            active.clear();
            for (int f = 0; f < m_; ++f) {
              const double* t = &theta[7 * f];
              const Vec3 y = rotated_[f] ? rotations_[f].to_local(q.x) : q.x;
              double q2 = 0;
              for (int a = 0; a < 3; ++a) {
                const double d = (y[a] - t[1 + a]) / t[4 + a];
                q2 += d * d;
              }
              if (q2 > reach[f]) continue;
              zero.x = y;
              gaussian_point_residuals(t, zero, rows_ == 4, r, normal ? j : nullptr);
              if (rotated_[f] && rows_ == 4) {  // ∇ and its rows back to world axes: R · local
                const Rot3& rf = rotations_[f];
                const Vec3 g = rf.to_world({r[1], r[2], r[3]});
                r[1] = g.x, r[2] = g.y, r[3] = g.z;
                if (normal)
                  for (int c = 0; c < 7; ++c) {
                    const Vec3 col = rf.to_world({j[7 + c], j[14 + c], j[21 + c]});
                    j[7 + c] = col.x, j[14 + c] = col.y, j[21 + c] = col.z;
                  }
              }
              for (int k = 0; k < rows_; ++k) res[k] += r[k];
              if (normal) {
                double* blk = &jb[std::size_t(active.size()) * 28];
                for (int k = 0; k < rows_; ++k) {
                  const double wk = k == 0 ? 1.0 : w_;
                  for (int c = 0; c < 7; ++c)
                    blk[7 * k + c] = wk * j[7 * k + c] * dtheta[7 * f + c];
                }
              }
              active.push_back(f);
            }
            for (int k = 1; k < rows_; ++k) res[k] *= w_;
            for (int k = 0; k < rows_; ++k) out.cost += res[k] * res[k];
            if (!normal) continue;
            const int na = int(active.size());
            for (int u = 0; u < na; ++u) {
              const double* ju = &jb[std::size_t(u) * 28];
              const int fu = active[u];
              for (int c = 0; c < 7; ++c) {
                double s = 0;
                for (int k = 0; k < rows_; ++k) s += ju[7 * k + c] * res[k];
                out.g[7 * fu + c] += s;
              }
              for (int v = u; v < na; ++v) {
                const double* jv = &jb[std::size_t(v) * 28];
                const int fv = active[v];
                // fu < fv because active is in function order: block (fu, fv) is upper.
                double* block = &out.a[std::size_t(7 * fu) * n + 7 * fv];
                if (rows_ == 4) {  // fixed sizes: Eigen's vectorised 7×4 · 4×7 product
                  using Rows = Eigen::Matrix<double, 4, 7, Eigen::RowMajor>;
                  Eigen::Map<Eigen::Matrix<double, 7, 7, Eigen::RowMajor>, 0, Eigen::OuterStride<>>
                      a_uv(block, 7, 7, Eigen::OuterStride<>(n));
                  a_uv.noalias() +=
                      Eigen::Map<const Rows>(ju).transpose() * Eigen::Map<const Rows>(jv);
                  continue;
                }
                for (int c = 0; c < 7; ++c)
                  for (int d = 0; d < 7; ++d) block[std::size_t(c) * n + d] += ju[c] * jv[d];
              }
            }
          }
        },
        kBlock);
    double cost = 0;
    if (normal) {
      normal->a.assign(std::size_t(n) * n, 0.0);
      normal->g.assign(n, 0.0);
    }
    for (const Normal& part : partial) {
      cost += part.cost;
      if (!normal) continue;
      for (std::size_t k = 0; k < part.a.size(); ++k) normal->a[k] += part.a[k];
      for (int k = 0; k < n; ++k) normal->g[k] += part.g[k];
    }
    if (normal) {
      for (int r0 = 0; r0 < n; ++r0)
        for (int c = 0; c < r0; ++c)
          normal->a[std::size_t(r0) * n + c] = normal->a[std::size_t(c) * n + r0];
      normal->cost = 0.5 * cost;
    }
    return 0.5 * cost;
  }

 private:
  std::span<const WindowPoint> points_;
  std::span<const GaussianBounds> bounds_;
  int rows_;
  double w_;
  int m_;
  double cutoff_;
  std::vector<Rot3> rotations_;
  std::vector<char> rotated_;
};

}  // namespace

JointFitResult joint_fit(std::span<const WindowPoint> points, std::span<Gaussian> functions,
                         std::span<const GaussianBounds> bounds, bool h1, double gradient_weight,
                         int max_iterations, double cutoff) {
  JointFitResult result;
  const int m = int(functions.size());
  // Rotated functions: their centre and its bounds in their own axes (the range as a cube, since a
  // box turns under the rotation).
  std::vector<Rot3> rotations(m);
  std::vector<char> rotated(m, 0);
  std::vector<GaussianBounds> local(bounds.begin(), bounds.end());
  std::vector<Vec3> centre(m);
  for (int j = 0; j < m; ++j) {
    centre[j] = to_double(functions[j].center);
    if (functions[j].axis_aligned()) continue;
    rotated[j] = 1;
    rotations[j] = rotation_matrix(functions[j].rotation);
    centre[j] = rotations[j].to_local(centre[j]);
    local[j].centre = rotations[j].to_local(bounds[j].centre);
    const double range =
        std::max({bounds[j].centre_range.x, bounds[j].centre_range.y, bounds[j].centre_range.z});
    local[j].centre_range = {range, range, range};
  }
  Problem problem(points, local, h1, gradient_weight, cutoff, rotations, rotated);
  const int n = problem.size();
  Eigen::VectorXd p(n);
  for (int j = 0; j < m; ++j) {
    const Gaussian& g = functions[j];
    const GaussianBounds& b = local[j];
    double theta[7] = {g.weight,
                       centre[j].x,
                       centre[j].y,
                       centre[j].z,
                       std::clamp<double>(g.sigma.x, b.sigma_lo.x, b.sigma_hi.x),
                       std::clamp<double>(g.sigma.y, b.sigma_lo.y, b.sigma_hi.y),
                       std::clamp<double>(g.sigma.z, b.sigma_lo.z, b.sigma_hi.z)};
    b.free(theta, p.data() + 7 * j);
  }
  // Cost at the start (the functions clamped into their bounds): what must be beaten.
  Normal normal;
  double cost = problem.evaluate(p.data(), &normal);
  result.cost_before = cost;
  result.cost_after = cost;
  if (!std::isfinite(cost)) return result;
  double mu = 0, nu = 2;
  {
    double dmax = 0;
    for (int k = 0; k < n; ++k) dmax = std::max(dmax, normal.a[std::size_t(k) * n + k]);
    mu = 1e-4 * std::max(dmax, 1e-300);
  }
  Eigen::VectorXd trial(n);
  int small_steps = 0;
  for (int it = 0; it < max_iterations; ++it) {
    result.iterations = it + 1;
    Eigen::Map<const Eigen::MatrixXd> a(normal.a.data(), n, n);
    Eigen::Map<const Eigen::VectorXd> g(normal.g.data(), n);
    if (g.lpNorm<Eigen::Infinity>() < 1e-14 * std::max(cost, 1e-300)) break;
    Eigen::MatrixXd lhs = a;
    for (int k = 0; k < n; ++k) lhs(k, k) += mu * std::max(a(k, k), 1e-12 * mu + 1e-300);
    Eigen::LDLT<Eigen::MatrixXd> ldlt(lhs);
    const Eigen::VectorXd delta = ldlt.solve(-g);
    if (!delta.allFinite()) {
      mu *= nu;
      nu *= 2;
      continue;
    }
    trial = p + delta;
    const double cost_new = problem.evaluate(trial.data(), nullptr);
    // Predicted reduction of the damped model: ½ δᵀ(μ D δ − g).
    double predicted = 0;
    for (int k = 0; k < n; ++k)
      predicted += 0.5 * delta[k] * (mu * std::max(a(k, k), 1e-12 * mu + 1e-300) * delta[k] - g[k]);
    const double rho = predicted > 0 ? (cost - cost_new) / predicted : -1;
    if (std::isfinite(cost_new) && cost_new < cost && rho > 0) {
      const double gain = cost - cost_new;
      p = trial;
      cost = problem.evaluate(p.data(), &normal);
      mu *= std::max(1.0 / 3.0, 1 - std::pow(2 * rho - 1, 3));
      nu = 2;
      small_steps = gain < 1e-6 * cost ? small_steps + 1 : 0;
      if (small_steps >= 2) break;
    } else {
      mu *= nu;
      nu *= 2;
      if (mu > 1e20) break;
    }
  }
  result.cost_after = cost;
  if (!(cost < result.cost_before)) return result;
  std::vector<double> theta, dtheta;
  problem.natural(p.data(), theta, dtheta);
  for (int j = 0; j < m; ++j) {
    const double* t = &theta[7 * j];
    functions[j].weight = float(t[0]);
    const Vec3 mu = rotated[j] ? rotations[j].to_world({t[1], t[2], t[3]}) : Vec3{t[1], t[2], t[3]};
    functions[j].center = to_float(mu);
    functions[j].sigma = {float(t[4]), float(t[5]), float(t[6])};
  }
  return result;
}

}  // namespace funcvol
