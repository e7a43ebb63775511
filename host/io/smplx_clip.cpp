#include "host/io/smplx_clip.h"

#include <cmath>

#include "host/io/input_file.h"
#include "host/io/npz.h"

namespace sigcl::io {
namespace {

// The rows of a [T, width] array, with errors that say what the field should hold.
std::vector<double> rows(const NpyArray& a, std::size_t width, const std::string& meaning,
                         double max_abs) {
  if (a.shape.size() != 2 || a.shape[1] != width) {
    std::string got =
        a.shape.size() == 2 ? std::to_string(a.shape[1]) + " columns" : "shape " + a.shape_text();
    if (a.shape.size() == 2 && a.shape[1] == 156) got += " (SMPL-H: 52 joints)";
    fail_input(a.origin,
               "expected " + std::to_string(width) + " columns (" + meaning + "), got " + got);
  }
  std::vector<double> v = a.as_float64();
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]) || std::fabs(v[i]) > max_abs)
      fail_input(a.origin,
                 std::string(std::isfinite(v[i]) ? "value" : "non-finite value") + " " +
                     number_text(v[i]) + " at frame " + std::to_string(i / width) + ", column " +
                     std::to_string(i % width) +
                     (std::isfinite(v[i]) ? ", beyond ±" + number_text(max_abs) : std::string()));
  return v;
}

}  // namespace

motion::PoseTrack parse_smplx_poses(std::string bytes, const std::string& origin, double* fps) {
  const NpzReader npz = NpzReader::from_bytes(std::move(bytes), origin);
  const char* rate_key = npz.has("mocap_frame_rate")  ? "mocap_frame_rate"
                         : npz.has("mocap_framerate") ? "mocap_framerate"
                                                      : nullptr;
  if (!rate_key)
    fail_input(origin,
               "missing the frame rate: expected \"mocap_frame_rate\" (BEAT2) or "
               "\"mocap_framerate\" (AMASS)");
  const double rate = npz.get(rate_key).as_scalar();
  if (!(rate > 0 && rate <= kMaxClipFps))
    fail_input(origin + ": " + rate_key, "expected a frame rate in (0, " +
                                             std::to_string(int(kMaxClipFps)) + "], got " +
                                             number_text(rate));
  motion::PoseTrack track;
  const NpyArray poses = npz.get("poses");
  // The length is checked on the shape, before the values are converted (8 bytes each).
  const double frames = poses.shape.empty() ? 0 : static_cast<double>(poses.shape[0]);
  if (frames / rate > kMaxClipSeconds)
    fail_input(origin + ": poses", number_text(frames) + " frames at " + number_text(rate) +
                                       " FPS is longer than the limit of " +
                                       std::to_string(int(kMaxClipSeconds)) + " s");
  track.poses = rows(poses, motion::kPoseWidth, "55 SMPL-X joints x 3 axis-angle", kMaxAxisAngle);
  track.n_frames = static_cast<int>(track.poses.size() / motion::kPoseWidth);
  if (track.n_frames < 1) fail_input(origin + ": poses", "expected at least one frame, got 0");
  if (npz.has("trans")) {
    track.trans = rows(npz.get("trans"), 3, "root translation xyz", kMaxTranslation);
    if (track.trans.size() / 3 != static_cast<std::size_t>(track.n_frames))
      fail_input(origin + ": trans", "expected " + std::to_string(track.n_frames) +
                                         " frames like poses, got " +
                                         std::to_string(track.trans.size() / 3));
  } else {
    track.trans.assign(static_cast<std::size_t>(track.n_frames) * 3, 0.0);
  }
  *fps = rate;
  return track;
}

MotionClip parse_smplx_clip(std::string bytes, const std::string& origin) {
  MotionClip clip;
  const motion::PoseTrack file = parse_smplx_poses(std::move(bytes), origin, &clip.source_fps);
  clip.source_frames = file.n_frames;
  const motion::PoseTrack at30 = motion::resample_clip(file, clip.source_fps, motion::kFps);
  clip.n_frames = at30.n_frames;
  clip.rot6d = motion::poses_to_rot6d(at30.poses, at30.n_frames);
  clip.trans.assign(at30.trans.begin(), at30.trans.end());
  return clip;
}

MotionClip load_smplx_clip(const std::string& path) {
  return parse_smplx_clip(read_input_file(path), path);
}

}  // namespace sigcl::io
