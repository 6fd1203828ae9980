// Oriented ellipsoids (core/rotation.h, Gaussian::rotation) against independent computations:
// the covariance form exp(−½ dᵀ Σ⁻¹ d) with Σ = R diag(σ²) Rᵀ built by Eigen, finite differences,
// and the support box against sampled points of the ellipsoid's surface.
#include "funcvol/core/rotation.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "funcvol/core/gaussian.h"

namespace funcvol {
namespace {

Quatf unit_quaternion(std::mt19937& rng) {
  std::normal_distribution<double> n;
  double w = n(rng), x = n(rng), y = n(rng), z = n(rng);
  const double s = std::sqrt(w * w + x * x + y * y + z * z);
  return {float(w / s), float(x / s), float(y / s), float(z / s)};
}

Gaussian rotated(std::mt19937& rng) {
  return {0.7f, {0.45f, 0.5f, 0.55f}, {0.12f, 0.03f, 0.06f}, unit_quaternion(rng)};
}

TEST(Rotation, MatrixIsOrthonormalAndQuaternionRoundTrips) {
  std::mt19937 rng(3);
  for (int t = 0; t < 100; ++t) {
    const Quatf q = unit_quaternion(rng);
    const Rot3 r = rotation_matrix(q);
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m(i, j) = r.m[i][j];
    EXPECT_NEAR((m.transpose() * m - Eigen::Matrix3d::Identity()).norm(), 0, 1e-6);
    EXPECT_NEAR(m.determinant(), 1, 1e-6);
    // Eigen's own quaternion → matrix (w first in its constructor).
    const Eigen::Matrix3d e =
        Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
    EXPECT_NEAR((m - e).norm(), 0, 1e-6);
    const Rot3 back = rotation_matrix(quaternion_of(r));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(back.m[i][j], r.m[i][j], 1e-6);
  }
  EXPECT_TRUE(quaternion_of(Rot3{}).identity());
}

TEST(OrientedGaussian, ValueIsTheCovarianceForm) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.3, 0.7);
  for (int t = 0; t < 20; ++t) {
    const Gaussian g = rotated(rng);
    const Eigen::Matrix3d r =
        Eigen::Quaterniond(g.rotation.w, g.rotation.x, g.rotation.y, g.rotation.z)
            .normalized()
            .toRotationMatrix();
    const Eigen::Vector3d s2(double(g.sigma.x) * g.sigma.x, double(g.sigma.y) * g.sigma.y,
                             double(g.sigma.z) * g.sigma.z);
    const Eigen::Matrix3d cov = r * s2.asDiagonal() * r.transpose();
    for (int k = 0; k < 20; ++k) {
      const Vec3 x{u(rng), u(rng), u(rng)};
      const Eigen::Vector3d d(x.x - g.center.x, x.y - g.center.y, x.z - g.center.z);
      const double expect = double(g.weight) * std::exp(-0.5 * d.dot(cov.inverse() * d));
      EXPECT_NEAR(g.value(x), expect, 1e-12);
    }
  }
}

TEST(OrientedGaussian, GradientMatchesCentralDifferences) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.35, 0.65);
  for (int t = 0; t < 20; ++t) {
    const Gaussian g = rotated(rng);
    const Vec3 x{u(rng), u(rng), u(rng)};
    const Vec3 grad = g.gradient(x);
    for (int a = 0; a < 3; ++a) {
      const double h = 1e-7;
      Vec3 xp = x, xm = x;
      xp[a] += h;
      xm[a] -= h;
      const double numeric = (g.value(xp) - g.value(xm)) / (2 * h);
      EXPECT_NEAR(grad[a], numeric, 1e-5 * (1 + std::abs(numeric))) << "axis " << a;
    }
  }
}

TEST(OrientedGaussian, SupportBoxIsTheEllipsoidsBoundingBox) {
  // Points of the cutoff ellipsoid μ + ρ R (σ ∘ n), n on the unit sphere: all inside the box, and
  // the box's faces touched (to within sampling).
  std::mt19937 rng(11);
  std::normal_distribution<double> n;
  for (int t = 0; t < 10; ++t) {
    const Gaussian g = rotated(rng);
    const double cutoff = 1e-3;
    const Box3 box = g.support(cutoff);
    const double rho = std::sqrt(2 * std::log(double(g.weight) / cutoff));
    const Rot3 r = rotation_matrix(g.rotation);
    Box3 seen;
    for (int k = 0; k < 20000; ++k) {
      Vec3 v{n(rng), n(rng), n(rng)};
      const double len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
      const Vec3 local{rho * g.sigma.x * v.x / len, rho * g.sigma.y * v.y / len,
                       rho * g.sigma.z * v.z / len};
      const Vec3 p = to_double(g.center) + r.to_world(local);
      EXPECT_NEAR(std::abs(g.value(p)), cutoff, 1e-9);
      EXPECT_TRUE(box.contains(p));
      seen.expand(p);
    }
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(seen.lo[a], box.lo[a], 0.02 * (box.hi[a] - box.lo[a]));
      EXPECT_NEAR(seen.hi[a], box.hi[a], 0.02 * (box.hi[a] - box.lo[a]));
    }
  }
}

TEST(OrientedGaussian, IdentityIsExactlyTheAxisAlignedFormula) {
  const Gaussian a{0.8f, {0.4f, 0.5f, 0.6f}, {0.1f, 0.05f, 0.2f}};
  Gaussian b = a;
  b.rotation = {1, 0, 0, 0};
  const Vec3 x{0.43, 0.52, 0.61};
  EXPECT_TRUE(b.axis_aligned());
  EXPECT_EQ(a.value(x), b.value(x));
  // A rotation by 90° about z swaps the roles of σx and σy.
  Gaussian c = a;
  c.rotation = {float(std::sqrt(0.5)), 0, 0, float(std::sqrt(0.5))};
  Gaussian swapped{0.8f, {0.4f, 0.5f, 0.6f}, {0.05f, 0.1f, 0.2f}};
  EXPECT_NEAR(c.value(x), swapped.value(x), 1e-6);
  EXPECT_NEAR(c.support().hi.x, swapped.support().hi.x, 1e-6);
}

}  // namespace
}  // namespace funcvol
