#pragma once
// World joint positions of a motion on a rest skeleton: what a renderer draws. The same rig as
// the BVH export (host/io/bvh.h): identity rest rotations, bone vectors from the rest joints,
// root at rest pelvis + trans.
#include <vector>

#include "host/motion/rest_skeleton.h"
#include "host/motion/smplx_pose.h"

namespace sigcl::motion {

// Per frame, global rotation G_j = G_parent · R_j and position
// p_j = p_parent + G_parent · (rest_j − rest_parent). Returns [T, 55] positions in metres.
std::vector<Vec3> forward_kinematics(const RestSkeleton& skeleton, const PoseTrack& motion);

}  // namespace sigcl::motion
