#pragma once
// Rotations as SMPL-X and the model use them, in double precision. Matrices are row-major and act
// on column vectors (v' = R v), as smplx's batch_rodrigues. The 6D form is
// docs/design.md#features': the first two ROWS [R00 R01 R02 R10 R11 R12], inverted by Gram-Schmidt.
#include <array>

namespace sigcl::motion {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major
using Rot6d = std::array<double, 6>;

struct Quat {  // unit quaternion w + xi + yj + zk
  double w = 1, x = 0, y = 0, z = 0;
};

Mat3 axis_angle_to_matrix(const Vec3& aa);
// The axis-angle vector with angle in [0, π]; exact near 0 and near π (via the quaternion).
Vec3 matrix_to_axis_angle(const Mat3& r);

Rot6d matrix_to_rot6d(const Mat3& r);
// Gram-Schmidt on the two rows: b1 = n(a1), b2 = n(a2 − (b1·a2) b1), b3 = b1 × b2. Degenerate
// input (a zero or parallel row) falls back to a valid rotation instead of producing NaN.
Mat3 rot6d_to_matrix(const double* r6);

Quat axis_angle_to_quat(const Vec3& aa);
Vec3 quat_to_axis_angle(const Quat& q);
Quat matrix_to_quat(const Mat3& r);
Mat3 quat_to_matrix(const Quat& q);
// Shortest-path spherical interpolation, t in [0, 1]; nlerp when the two are nearly equal.
Quat slerp(Quat a, Quat b, double t);

Mat3 multiply(const Mat3& a, const Mat3& b);
Mat3 transpose(const Mat3& r);
Vec3 apply(const Mat3& r, const Vec3& v);
// The angle (radians) of the rotation a⁻¹·b: how far apart two rotations are.
double angle_between(const Mat3& a, const Mat3& b);

}  // namespace sigcl::motion
