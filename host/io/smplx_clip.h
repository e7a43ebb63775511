#pragma once
// Gesture clips as AMASS/BEAT2 store them: an .npz with `poses` [T, 165] axis-angle for the 55
// SMPL-X joints, optional `trans` [T, 3], and the rate in `mocap_frame_rate` (BEAT2) or
// `mocap_framerate` (AMASS). Loaded clips are resampled to 30 FPS and converted to rot6d.
#include <string>
#include <vector>

#include "host/motion/smplx_pose.h"

namespace sigcl::io {

constexpr double kMaxClipSeconds = 600;  // a gesture is seconds long; 10 minutes is not a gesture
constexpr double kMaxClipFps = 1000;
// Values a clip may hold: axis-angle components in radians and root translation in metres.
// Beyond them a file is not a motion (and 1e300 overflows the rotation's norm to NaN, or the
// float32 translation to infinity).
constexpr double kMaxAxisAngle = 1e4;
constexpr double kMaxTranslation = 1e4;

struct MotionClip {
  int n_frames = 0;          // N_m, at 30 FPS
  std::vector<float> rot6d;  // [N_m, 330]
  std::vector<float> trans;  // [N_m, 3]; zeros when the file has no `trans`
  double source_fps = 0;     // the file's rate
  int source_frames = 0;     // the file's T
};

// The clip in file form (validated: widths, finite values, rate, length), not yet resampled.
motion::PoseTrack parse_smplx_poses(std::string bytes, const std::string& origin, double* fps);

MotionClip parse_smplx_clip(std::string bytes, const std::string& origin);
MotionClip load_smplx_clip(const std::string& path);

}  // namespace sigcl::io
