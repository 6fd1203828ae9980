// core/rotation: the orientation of an ellipsoidal Gaussian (paper §3.3: "arbitrary directional
// ellipsoids" as a drop-in basis). Stored as a unit quaternion in float32 (w, x, y, z), used as a
// 3×3 rotation matrix in double whose column a is the direction of the ellipsoid's axis a (the
// axis that σ_a measures). The identity quaternion is the paper's axis-aligned ellipsoid.
#pragma once
#include <cmath>

#include "funcvol/core/vec3.h"

namespace funcvol {

struct Quatf {
  float w = 1, x = 0, y = 0, z = 0;
  // Exactly the identity: the axis-aligned ellipsoid (every fast path keys on this).
  constexpr bool identity() const { return w == 1 && x == 0 && y == 0 && z == 0; }
  friend constexpr bool operator==(Quatf a, Quatf b) = default;
};

struct Rot3 {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // m[row][column]
  // Rᵀ d: a world vector in the ellipsoid's axes.
  Vec3 to_local(Vec3 d) const {
    return {m[0][0] * d.x + m[1][0] * d.y + m[2][0] * d.z,
            m[0][1] * d.x + m[1][1] * d.y + m[2][1] * d.z,
            m[0][2] * d.x + m[1][2] * d.y + m[2][2] * d.z};
  }
  // R u: a vector in the ellipsoid's axes, in world axes.
  Vec3 to_world(Vec3 u) const {
    return {m[0][0] * u.x + m[0][1] * u.y + m[0][2] * u.z,
            m[1][0] * u.x + m[1][1] * u.y + m[1][2] * u.z,
            m[2][0] * u.x + m[2][1] * u.y + m[2][2] * u.z};
  }
  Vec3 column(int a) const { return {m[0][a], m[1][a], m[2][a]}; }
};

// The rotation of q / |q| (q ≠ 0).
inline Rot3 rotation_matrix(Quatf q) {
  Rot3 r;
  if (q.identity()) return r;
  double w = q.w, x = q.x, y = q.y, z = q.z;
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
  r.m[0][0] = 1 - 2 * (y * y + z * z);
  r.m[0][1] = 2 * (x * y - w * z);
  r.m[0][2] = 2 * (x * z + w * y);
  r.m[1][0] = 2 * (x * y + w * z);
  r.m[1][1] = 1 - 2 * (x * x + z * z);
  r.m[1][2] = 2 * (y * z - w * x);
  r.m[2][0] = 2 * (x * z - w * y);
  r.m[2][1] = 2 * (y * z + w * x);
  r.m[2][2] = 1 - 2 * (x * x + y * y);
  return r;
}

// The unit quaternion of a rotation matrix (Shepperd's method), with w ≥ 0, rounded to float.
inline Quatf quaternion_of(const Rot3& r) {
  const auto& m = r.m;
  const double tr = m[0][0] + m[1][1] + m[2][2];
  double w, x, y, z;
  if (tr > 0) {
    const double s = 2 * std::sqrt(1 + tr);
    w = 0.25 * s, x = (m[2][1] - m[1][2]) / s, y = (m[0][2] - m[2][0]) / s,
    z = (m[1][0] - m[0][1]) / s;
  } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
    const double s = 2 * std::sqrt(1 + m[0][0] - m[1][1] - m[2][2]);
    w = (m[2][1] - m[1][2]) / s, x = 0.25 * s, y = (m[0][1] + m[1][0]) / s,
    z = (m[0][2] + m[2][0]) / s;
  } else if (m[1][1] > m[2][2]) {
    const double s = 2 * std::sqrt(1 + m[1][1] - m[0][0] - m[2][2]);
    w = (m[0][2] - m[2][0]) / s, x = (m[0][1] + m[1][0]) / s, y = 0.25 * s,
    z = (m[1][2] + m[2][1]) / s;
  } else {
    const double s = 2 * std::sqrt(1 + m[2][2] - m[0][0] - m[1][1]);
    w = (m[1][0] - m[0][1]) / s, x = (m[0][2] + m[2][0]) / s, y = (m[1][2] + m[2][1]) / s,
    z = 0.25 * s;
  }
  if (w < 0) w = -w, x = -x, y = -y, z = -z;
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  return {float(w / n), float(x / n), float(y / n), float(z / n)};
}

}  // namespace funcvol
