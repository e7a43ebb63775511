#pragma once
// BVH export of an SMPL-X motion for Blender (and its parser, which the tests and tools use).
//
// Layout: the 55 joints in docs/design.md#features order as a depth-first hierarchy (a joint's
// children in index order), joint names as smplx's; leaf joints end in an `End Site`. The root has
// `CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation`, every other joint
// `CHANNELS 3 Zrotation Yrotation Xrotation`: the local rotation is R = Rz(z)·Ry(y)·Rx(x), in
// degrees, applied to column vectors (the CMU convention Blender's importer reads). OFFSETs are
// rest-pose bone vectors (child − parent) in metres; the rest pose has identity rotations, as
// SMPL-X's, so channels are the SMPL-X local rotations unchanged. The root OFFSET is 0 and its
// position channels are the world pelvis position (rest pelvis + trans), which importers that add
// the OFFSET and those that do not read alike. Axes are SMPL-X's (+Y up, +Z forward): Blender's BVH
// import defaults (Forward −Z, Up Y) stand the body upright on its floor.
#include <string>
#include <vector>

#include "host/motion/rest_skeleton.h"
#include "host/motion/smplx_pose.h"

namespace sigcl::io {

constexpr std::size_t kMaxBvhJoints = 1024;
constexpr std::size_t kMaxBvhValues = std::size_t(1) << 28;

// The BVH text of `motion` (axis-angle poses [T, 165] + trans [T, 3]) at `fps`.
std::string format_bvh(const motion::RestSkeleton& skeleton, const motion::PoseTrack& motion,
                       double fps);
void write_bvh(const std::string& path, const motion::RestSkeleton& skeleton,
               const motion::PoseTrack& motion,
               double fps);  // atomic

struct BvhJoint {
  std::string name;
  int parent = -1;  // index into BvhFile::joints
  motion::Vec3 offset{};
  std::vector<std::string> channels;  // e.g. "Zrotation"
  bool has_end_site = false;
};

struct BvhFile {
  std::vector<BvhJoint> joints;  // in file order
  int channel_count = 0;
  int frames = 0;
  double frame_time = 0;
  std::vector<double> values;  // [frames, channel_count]
};

BvhFile parse_bvh(const std::string& text, const std::string& origin);

// R = Rz(z)·Ry(y)·Rx(x) from degrees, and back (the decomposition format_bvh writes).
motion::Mat3 bvh_zyx_to_matrix(double z_deg, double y_deg, double x_deg);
motion::Vec3 matrix_to_bvh_zyx(const motion::Mat3& r);  // {z, y, x} degrees

}  // namespace sigcl::io
