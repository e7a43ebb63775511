#pragma once
// glTF 2.0 binary (.glb) export of an SMPL-X motion, for Blender, three.js, Unity and Unreal.
//
// Layout: one node per joint, in docs/design.md#features order and named as smplx's, parented as
// the SMPL-X tree; each node's rest translation is its bone vector (child − parent, metres; the
// pelvis at its rest position) and its rest rotation is identity, as in the BVH export
// (host/io/bvh.h). A skin lists the 55 joints with inverse bind matrices (translation by −rest
// joint), so importers build an armature. One animation: a rotation channel per joint (the SMPL-X
// local rotations as quaternions, sign-continuous) and a translation channel for the pelvis (rest
// pelvis + trans), sampled at `fps`, LINEAR. Axes need no conversion: SMPL-X and glTF are both +Y
// up, +Z forward.
#include <string>

#include "host/motion/rest_skeleton.h"
#include "host/motion/smplx_pose.h"

namespace sigcl::io {

// The .glb bytes of `motion` (axis-angle poses [T, 165] + trans [T, 3]) at `fps`.
std::string format_glb(const motion::RestSkeleton& skeleton, const motion::PoseTrack& motion,
                       double fps);
void write_glb(const std::string& path, const motion::RestSkeleton& skeleton,
               const motion::PoseTrack& motion, double fps);  // atomic

}  // namespace sigcl::io
