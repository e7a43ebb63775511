#pragma once
// SMPL-X poses as files store them (axis-angle, [T, 165]) and as the model sees them (rot6d,
// [T, 330]), and resampling a clip to the model's 30 FPS.
#include <vector>

#include "host/motion/skeleton.h"

namespace sigcl::motion {

constexpr int kPoseWidth = kJoints * 3;  // 165: axis-angle of the 55 joints

// A clip in file form: poses [T, 165] axis-angle and root translation [T, 3], double.
struct PoseTrack {
  int n_frames = 0;
  std::vector<double> poses;
  std::vector<double> trans;
};

// [T, 165] axis-angle → [T, 330] rot6d.
std::vector<float> poses_to_rot6d(const std::vector<double>& poses, int n_frames);
// Rows of `stride` floats whose first 330 are rot6d → [T, 165] axis-angle.
std::vector<double> rot6d_to_poses(const float* rot6d, int n_frames, int stride);

// Resamples to `dst_fps`: output frame i is the source at time i/dst_fps, i.e. at source frame
// p = i·src_fps/dst_fps, interpolated between frames ⌊p⌋ and ⌊p⌋+1 — slerp per joint for
// rotations, linear for translation. The output spans the source's duration:
// N = ⌊(T−1)·dst_fps/src_fps + 1e-9⌋ + 1 frames. Equal rates return the input unchanged.
PoseTrack resample_clip(const PoseTrack& in, double src_fps, double dst_fps = kFps);

}  // namespace sigcl::motion
