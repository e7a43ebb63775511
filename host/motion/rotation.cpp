#include "host/motion/rotation.h"

#include <algorithm>
#include <cmath>

namespace sigcl::motion {
namespace {

constexpr double kTiny = 1e-12;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// A unit vector perpendicular to `a` (any one).
Vec3 perpendicular(const Vec3& a) {
  const Vec3 e = std::fabs(a[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 p = cross(a, e);
  const double n = norm(p);
  return {p[0] / n, p[1] / n, p[2] / n};
}

}  // namespace

Quat axis_angle_to_quat(const Vec3& aa) {
  const double angle = norm(aa);
  // sin(θ/2)/θ by its series near 0 keeps tiny rotations exact.
  const double k = angle < 1e-8 ? 0.5 - angle * angle / 48.0 : std::sin(0.5 * angle) / angle;
  return {std::cos(0.5 * angle), aa[0] * k, aa[1] * k, aa[2] * k};
}

Vec3 quat_to_axis_angle(const Quat& q_in) {
  Quat q = q_in;
  if (q.w < 0) q = {-q.w, -q.x, -q.y, -q.z};  // the short way round: angle in [0, π]
  const double s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  const double angle = 2.0 * std::atan2(s, q.w);
  const double k = s < 1e-8 ? 2.0 / std::max(q.w, kTiny) : angle / s;
  return {q.x * k, q.y * k, q.z * k};
}

Mat3 quat_to_matrix(const Quat& q_in) {
  const double n = std::sqrt(q_in.w * q_in.w + q_in.x * q_in.x + q_in.y * q_in.y + q_in.z * q_in.z);
  const double w = q_in.w / n, x = q_in.x / n, y = q_in.y / n, z = q_in.z / n;
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

Quat matrix_to_quat(const Mat3& r) {
  // Shepperd: start from the largest of w², x², y², z² so the division is well conditioned.
  const double t0 = r[0] + r[4] + r[8];
  Quat q;
  if (t0 >= r[0] && t0 >= r[4] && t0 >= r[8]) {
    const double s = std::sqrt(std::max(1.0 + t0, kTiny)) * 2;
    q = {0.25 * s, (r[7] - r[5]) / s, (r[2] - r[6]) / s, (r[3] - r[1]) / s};
  } else if (r[0] >= r[4] && r[0] >= r[8]) {
    const double s = std::sqrt(std::max(1.0 + r[0] - r[4] - r[8], kTiny)) * 2;
    q = {(r[7] - r[5]) / s, 0.25 * s, (r[1] + r[3]) / s, (r[2] + r[6]) / s};
  } else if (r[4] >= r[8]) {
    const double s = std::sqrt(std::max(1.0 + r[4] - r[0] - r[8], kTiny)) * 2;
    q = {(r[2] - r[6]) / s, (r[1] + r[3]) / s, 0.25 * s, (r[5] + r[7]) / s};
  } else {
    const double s = std::sqrt(std::max(1.0 + r[8] - r[0] - r[4], kTiny)) * 2;
    q = {(r[3] - r[1]) / s, (r[2] + r[6]) / s, (r[5] + r[7]) / s, 0.25 * s};
  }
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

Mat3 axis_angle_to_matrix(const Vec3& aa) { return quat_to_matrix(axis_angle_to_quat(aa)); }
Vec3 matrix_to_axis_angle(const Mat3& r) { return quat_to_axis_angle(matrix_to_quat(r)); }

Rot6d matrix_to_rot6d(const Mat3& r) { return {r[0], r[1], r[2], r[3], r[4], r[5]}; }

Mat3 rot6d_to_matrix(const double* r6) {
  Vec3 a1{r6[0], r6[1], r6[2]}, a2{r6[3], r6[4], r6[5]};
  double n1 = norm(a1);
  Vec3 b1 = n1 > kTiny ? Vec3{a1[0] / n1, a1[1] / n1, a1[2] / n1} : Vec3{1, 0, 0};
  const double d = dot(b1, a2);
  Vec3 b2{a2[0] - d * b1[0], a2[1] - d * b1[1], a2[2] - d * b1[2]};
  const double n2 = norm(b2);
  b2 = n2 > kTiny ? Vec3{b2[0] / n2, b2[1] / n2, b2[2] / n2} : perpendicular(b1);
  const Vec3 b3 = cross(b1, b2);
  return {b1[0], b1[1], b1[2], b2[0], b2[1], b2[2], b3[0], b3[1], b3[2]};
}

Quat slerp(Quat a, Quat b, double t) {
  double c = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
  if (c < 0) {  // q and −q are the same rotation: take the nearer one
    b = {-b.w, -b.x, -b.y, -b.z};
    c = -c;
  }
  double ka = 1 - t, kb = t;
  if (c < 0.9995) {
    const double theta = std::acos(std::min(c, 1.0));
    const double s = std::sin(theta);
    ka = std::sin((1 - t) * theta) / s;
    kb = std::sin(t * theta) / s;
  }
  Quat q{ka * a.w + kb * b.w, ka * a.x + kb * b.x, ka * a.y + kb * b.y, ka * a.z + kb * b.z};
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return c;
}

Mat3 transpose(const Mat3& r) { return {r[0], r[3], r[6], r[1], r[4], r[7], r[2], r[5], r[8]}; }

Vec3 apply(const Mat3& r, const Vec3& v) {
  return {r[0] * v[0] + r[1] * v[1] + r[2] * v[2], r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
          r[6] * v[0] + r[7] * v[1] + r[8] * v[2]};
}

double angle_between(const Mat3& a, const Mat3& b) {
  return norm(matrix_to_axis_angle(multiply(transpose(a), b)));
}

}  // namespace sigcl::motion
