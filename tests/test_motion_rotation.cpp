#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "host/motion/rotation.h"
#include "host/motion/smplx_pose.h"

using namespace sigcl::motion;

namespace {

double norm3(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// Rodrigues' formula written out, as an independent reference for axis_angle_to_matrix.
Mat3 rodrigues(const Vec3& aa) {
  const double th = norm3(aa);
  if (th == 0) return {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double x = aa[0] / th, y = aa[1] / th, z = aa[2] / th, c = std::cos(th), s = std::sin(th),
               C = 1 - c;
  return {c + x * x * C,     x * y * C - z * s, x * z * C + y * s, y * x * C + z * s, c + y * y * C,
          y * z * C - x * s, z * x * C - y * s, z * y * C + x * s, c + z * z * C};
}

Vec3 random_axis_angle(std::mt19937& rng, double max_angle) {
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0, max_angle);
  Vec3 axis{n(rng), n(rng), n(rng)};
  const double len = norm3(axis), angle = u(rng);
  return {axis[0] / len * angle, axis[1] / len * angle, axis[2] / len * angle};
}

}  // namespace

TEST_CASE("rotation: axis-angle to matrix matches Rodrigues' formula and is orthonormal",
          "[motion][rotation]") {
  std::mt19937 rng(7);
  for (int k = 0; k < 200; ++k) {
    const Vec3 aa = random_axis_angle(rng, M_PI);
    const Mat3 r = axis_angle_to_matrix(aa), ref = rodrigues(aa);
    for (int i = 0; i < 9; ++i) CHECK(r[i] == Approx(ref[i]).margin(1e-12));
    const Mat3 rtr = multiply(transpose(r), r);
    for (int i = 0; i < 9; ++i) CHECK(rtr[i] == Approx(i % 4 == 0 ? 1.0 : 0.0).margin(1e-12));
  }
  // A quarter turn about +Z takes +X to +Y (column-vector convention).
  const Vec3 y = apply(axis_angle_to_matrix({0, 0, M_PI / 2}), {1, 0, 0});
  CHECK(y[0] == Approx(0).margin(1e-15));
  CHECK(y[1] == Approx(1));
}

TEST_CASE("rotation: axis-angle -> 6D -> axis-angle round-trips, near 0 and near pi too",
          "[motion][rotation]") {
  std::mt19937 rng(11);
  std::vector<Vec3> cases = {
      {0, 0, 0}, {1e-9, 0, 0}, {0, 0, M_PI - 1e-7}, {0, M_PI - 1e-3, 0}, {2.0, -1.0, 0.5}};
  for (int k = 0; k < 500; ++k) cases.push_back(random_axis_angle(rng, M_PI - 1e-6));
  for (const Vec3& aa : cases) {
    const Rot6d r6 = matrix_to_rot6d(axis_angle_to_matrix(aa));
    const Vec3 back = matrix_to_axis_angle(rot6d_to_matrix(r6.data()));
    // Compare as rotations (near π, aa and −aa are the same one) and, away from π, as vectors.
    CHECK(angle_between(axis_angle_to_matrix(aa), axis_angle_to_matrix(back)) < 1e-9);
    if (norm3(aa) < M_PI - 1e-3)
      for (int c = 0; c < 3; ++c) CHECK(back[c] == Approx(aa[c]).margin(1e-9));
  }
}

TEST_CASE("rotation: the 6D form is the first two rows, Gram-Schmidt repairs a noisy pair",
          "[motion][rotation]") {
  const Mat3 r = axis_angle_to_matrix({0.3, -0.2, 0.9});
  const Rot6d r6 = matrix_to_rot6d(r);
  for (int i = 0; i < 6; ++i) CHECK(r6[i] == r[i]);  // R00 R01 R02 R10 R11 R12
  // Scaled, skewed rows (what a network outputs) still give a proper rotation whose first row
  // has the direction of the first input row.
  const double noisy[6] = {2 * r[0],          2 * r[1],          2 * r[2],
                           r[3] + 0.3 * r[0], r[4] + 0.3 * r[1], r[5] + 0.3 * r[2]};
  const Mat3 m = rot6d_to_matrix(noisy);
  for (int i = 0; i < 9; ++i) CHECK(m[i] == Approx(r[i]).margin(1e-12));
  // Degenerate input gives a rotation, not NaN.
  const double zeros[6] = {0, 0, 0, 0, 0, 0};
  const Mat3 z = rot6d_to_matrix(zeros);
  const Mat3 ztz = multiply(transpose(z), z);
  for (int i = 0; i < 9; ++i) CHECK(ztz[i] == Approx(i % 4 == 0 ? 1.0 : 0.0).margin(1e-12));
}

TEST_CASE("rotation: quaternion and matrix forms agree, slerp interpolates the angle",
          "[motion][rotation]") {
  std::mt19937 rng(3);
  for (int k = 0; k < 100; ++k) {
    const Vec3 aa = random_axis_angle(rng, M_PI);
    const Mat3 a = quat_to_matrix(axis_angle_to_quat(aa));
    const Mat3 b = quat_to_matrix(matrix_to_quat(a));
    CHECK(angle_between(a, axis_angle_to_matrix(aa)) < 1e-9);
    CHECK(angle_between(a, b) < 1e-9);
  }
  const Quat q0 = axis_angle_to_quat({0, 0, 0.2}), q1 = axis_angle_to_quat({0, 0, 1.4});
  CHECK(quat_to_axis_angle(slerp(q0, q1, 0.0))[2] == Approx(0.2));
  CHECK(quat_to_axis_angle(slerp(q0, q1, 1.0))[2] == Approx(1.4));
  CHECK(quat_to_axis_angle(slerp(q0, q1, 0.25))[2] == Approx(0.5));
  // −q is the same rotation as q: slerp takes the short way and does not spin through 2π.
  Quat neg = q1;
  neg = {-neg.w, -neg.x, -neg.y, -neg.z};
  CHECK(quat_to_axis_angle(slerp(q0, neg, 0.5))[2] == Approx(0.8));
  // Across ±π: from +170° to −170° about X is a 20° step through 180°, not 340° back.
  const Quat a = axis_angle_to_quat({170 * M_PI / 180, 0, 0}),
             b = axis_angle_to_quat({-170 * M_PI / 180, 0, 0});
  const Mat3 mid = quat_to_matrix(slerp(a, b, 0.5));
  CHECK(angle_between(mid, axis_angle_to_matrix({M_PI, 0, 0})) < 1e-9);
}

TEST_CASE("rotation: pose arrays convert both ways through rot6d", "[motion][rotation]") {
  std::mt19937 rng(5);
  const int t = 4;
  std::vector<double> poses;
  for (int i = 0; i < t * kJoints; ++i) {
    const Vec3 aa = random_axis_angle(rng, 2.5);
    poses.insert(poses.end(), aa.begin(), aa.end());
  }
  const std::vector<float> r6 = poses_to_rot6d(poses, t);
  REQUIRE(r6.size() == static_cast<std::size_t>(t) * kRotChannels);
  const std::vector<double> back = rot6d_to_poses(r6.data(), t, kRotChannels);
  for (std::size_t i = 0; i < poses.size(); ++i)
    CHECK(back[i] == Approx(poses[i]).margin(2e-6));  // float storage
}
