#include "host/motion/smplx_pose.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "host/motion/rotation.h"

namespace sigcl::motion {

std::vector<float> poses_to_rot6d(const std::vector<double>& poses, int n_frames) {
  if (poses.size() != static_cast<std::size_t>(n_frames) * kPoseWidth)
    throw std::invalid_argument("poses_to_rot6d: poses do not hold n_frames x 165 values");
  std::vector<float> out(static_cast<std::size_t>(n_frames) * kRotChannels);
  for (std::size_t j = 0; j < static_cast<std::size_t>(n_frames) * kJoints; ++j) {
    const double* a = &poses[3 * j];
    const Rot6d r = matrix_to_rot6d(axis_angle_to_matrix({a[0], a[1], a[2]}));
    for (int c = 0; c < kRot6d; ++c) out[kRot6d * j + c] = static_cast<float>(r[c]);
  }
  return out;
}

std::vector<double> rot6d_to_poses(const float* rot6d, int n_frames, int stride) {
  std::vector<double> out(static_cast<std::size_t>(n_frames) * kPoseWidth);
  for (int t = 0; t < n_frames; ++t)
    for (int j = 0; j < kJoints; ++j) {
      const float* f = rot6d + static_cast<std::size_t>(t) * stride + kRot6d * j;
      const double r6[6] = {f[0], f[1], f[2], f[3], f[4], f[5]};
      const Vec3 aa = matrix_to_axis_angle(rot6d_to_matrix(r6));
      for (int c = 0; c < 3; ++c) out[static_cast<std::size_t>(t) * kPoseWidth + 3 * j + c] = aa[c];
    }
  return out;
}

PoseTrack resample_clip(const PoseTrack& in, double src_fps, double dst_fps) {
  if (!(src_fps > 0) || !(dst_fps > 0) || in.n_frames < 1)
    throw std::invalid_argument("resample_clip: rates must be positive and the clip non-empty");
  if (src_fps == dst_fps) return in;
  const int n = static_cast<int>(std::floor((in.n_frames - 1) * dst_fps / src_fps + 1e-9)) + 1;
  PoseTrack out;
  out.n_frames = n;
  out.poses.resize(static_cast<std::size_t>(n) * kPoseWidth);
  out.trans.resize(static_cast<std::size_t>(n) * 3);
  const bool has_trans = in.trans.size() == static_cast<std::size_t>(in.n_frames) * 3;
  for (int i = 0; i < n; ++i) {
    const double p = i * src_fps / dst_fps;
    int f0 = static_cast<int>(std::floor(p + 1e-9));
    if (f0 > in.n_frames - 1) f0 = in.n_frames - 1;
    const int f1 = f0 + 1 < in.n_frames ? f0 + 1 : f0;
    const double w = f1 == f0 ? 0.0 : std::min(1.0, std::max(0.0, p - f0));
    for (int j = 0; j < kJoints; ++j) {
      const double* a = &in.poses[static_cast<std::size_t>(f0) * kPoseWidth + 3 * j];
      const double* b = &in.poses[static_cast<std::size_t>(f1) * kPoseWidth + 3 * j];
      const Quat q =
          slerp(axis_angle_to_quat({a[0], a[1], a[2]}), axis_angle_to_quat({b[0], b[1], b[2]}), w);
      const Vec3 aa = quat_to_axis_angle(q);
      for (int c = 0; c < 3; ++c)
        out.poses[static_cast<std::size_t>(i) * kPoseWidth + 3 * j + c] = aa[c];
    }
    for (int c = 0; c < 3; ++c)
      out.trans[3 * static_cast<std::size_t>(i) + c] =
          has_trans ? (1 - w) * in.trans[3 * static_cast<std::size_t>(f0) + c] +
                          w * in.trans[3 * static_cast<std::size_t>(f1) + c]
                    : 0.0;
  }
  return out;
}

}  // namespace sigcl::motion
