#pragma once
// What `sigcl generate` writes: the denormalised motion [L, 337] as a BEAT2-compatible .npz
// (docs/design.md#files) and as BVH.
#include <string>
#include <vector>

#include "host/io/npz.h"
#include "host/motion/rest_skeleton.h"
#include "host/motion/smplx_pose.h"

namespace sigcl::io {

constexpr int kBeat2Betas = 300;
constexpr int kBeat2Expressions = 100;

// Features [L, 337] (rot6d of 55 joints, trans, foot contacts; denormalised) → axis-angle poses
// [L, 165] (Gram-Schmidt, then the quaternion's axis-angle) and trans [L, 3].
motion::PoseTrack features_to_pose_track(const std::vector<float>& motion, int n_frames);

// `poses` [T,165] f4, `trans` [T,3] f4, `betas` [300] f4 zeros, `expressions` [T,100] f4 zeros,
// `model` 'smplx2020' and `gender` 'neutral' (0-d '<U'), `mocap_frame_rate` 30 (0-d '<i8').
NpzWriter beat2_npz(const motion::PoseTrack& motion);
void write_beat2_npz(const std::string& path, const motion::PoseTrack& motion);  // atomic

}  // namespace sigcl::io
