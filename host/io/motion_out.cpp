#include "host/io/motion_out.h"

#include <stdexcept>

namespace sigcl::io {

motion::PoseTrack features_to_pose_track(const std::vector<float>& features, int n_frames) {
  if (n_frames < 0 || features.size() != static_cast<std::size_t>(n_frames) * motion::kFeatures)
    throw std::invalid_argument("features_to_pose_track: expected n_frames x 337 features");
  motion::PoseTrack m;
  m.n_frames = n_frames;
  m.poses = motion::rot6d_to_poses(features.data(), n_frames, motion::kFeatures);
  m.trans.resize(static_cast<std::size_t>(n_frames) * 3);
  for (std::size_t t = 0; t < static_cast<std::size_t>(n_frames); ++t)
    for (int c = 0; c < 3; ++c)
      m.trans[3 * t + c] = features[t * motion::kFeatures + motion::kTransOffset + c];
  return m;
}

NpzWriter beat2_npz(const motion::PoseTrack& m) {
  const auto t = static_cast<std::size_t>(m.n_frames);
  NpzWriter npz;
  npz.add("poses", NpyArray::from_float32({t, motion::kPoseWidth},
                                          std::vector<float>(m.poses.begin(), m.poses.end())));
  npz.add("trans",
          NpyArray::from_float32({t, 3}, std::vector<float>(m.trans.begin(), m.trans.end())));
  npz.add("betas", NpyArray::from_float32({kBeat2Betas}, std::vector<float>(kBeat2Betas, 0.0f)));
  npz.add("expressions", NpyArray::from_float32({t, kBeat2Expressions},
                                                std::vector<float>(t * kBeat2Expressions, 0.0f)));
  npz.add("model", NpyArray::from_string("smplx2020"));
  npz.add("gender", NpyArray::from_string("neutral"));
  npz.add("mocap_frame_rate", NpyArray::from_int64({}, {motion::kFps}));
  return npz;
}

void write_beat2_npz(const std::string& path, const motion::PoseTrack& m) {
  beat2_npz(m).write(path);
}

}  // namespace sigcl::io
