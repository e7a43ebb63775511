#include "host/motion/forward_kinematics.h"

#include <stdexcept>

namespace sigcl::motion {

std::vector<Vec3> forward_kinematics(const RestSkeleton& sk, const PoseTrack& m) {
  const auto t_count = static_cast<std::size_t>(m.n_frames);
  if (m.poses.size() != t_count * kPoseWidth || m.trans.size() != t_count * 3)
    throw std::invalid_argument("forward_kinematics: expected poses [T,165] and trans [T,3]");
  std::vector<Vec3> out(t_count * kJoints);
  std::vector<Mat3> global(kJoints);
  for (std::size_t t = 0; t < t_count; ++t) {
    Vec3* pos = &out[t * kJoints];
    // Parents precede children in SMPL-X order, so one pass in index order suffices.
    for (int j = 0; j < kJoints; ++j) {
      const double* a = &m.poses[t * kPoseWidth + 3 * j];
      const Mat3 local = axis_angle_to_matrix({a[0], a[1], a[2]});
      const int p = joint_parents()[j];
      if (p < 0) {
        global[j] = local;
        for (int c = 0; c < 3; ++c) pos[j][c] = sk.joints[j][c] + m.trans[3 * t + c];
        continue;
      }
      global[j] = multiply(global[p], local);
      const Vec3 bone{sk.joints[j][0] - sk.joints[p][0], sk.joints[j][1] - sk.joints[p][1],
                      sk.joints[j][2] - sk.joints[p][2]};
      const Vec3 r = apply(global[p], bone);
      for (int c = 0; c < 3; ++c) pos[j][c] = pos[p][c] + r[c];
    }
  }
  return out;
}

}  // namespace sigcl::motion
