#include "host/render/scene.h"

#include <filesystem>

#include "host/io/input_file.h"
#include "host/io/json_input.h"
#include "host/io/smplx_clip.h"
#include "host/motion/forward_kinematics.h"
#include "host/motion/skeleton.h"

namespace sigcl::render {

constexpr std::size_t kMaxSummaryGestures = 1 << 16;

MotionFile load_motion(const std::string& npz_path) {
  MotionFile m;
  m.track = io::parse_smplx_poses(io::read_input_file(npz_path), npz_path, &m.fps);
  m.path = npz_path;
  return m;
}

Scene make_scene(const MotionFile& m, const motion::RestSkeleton& skeleton) {
  Scene s;
  s.fps = m.fps;
  s.frames = m.track.n_frames;
  s.positions = motion::forward_kinematics(skeleton, m.track);
  s.title = std::filesystem::path(m.path).filename().string();
  return s;
}

std::vector<Highlight> load_highlights(const std::string& path, int frames) {
  const nlohmann::json doc = io::parse_json(io::read_input_file(path, io::kMaxJsonBytes), path);
  const io::JsonField root(doc, path);
  const std::int64_t n = root.at("frames").as_integer();
  if (n != frames)
    io::fail_input(path, "frames: " + std::to_string(n) + ", but the motion has " +
                             std::to_string(frames) + ": the summary of another output");
  std::vector<Highlight> out;
  if (!root.has("gestures")) return out;
  const io::JsonField list = root.at("gestures");
  for (std::size_t i = 0, count = list.array_size(kMaxSummaryGestures); i < count; ++i) {
    const io::JsonField g = list.at(i);
    // A tag that fell outside the motion, or a run with --jmi-mode none, injected nothing.
    if (!g.has("applied") || !g.at("applied").value().is_boolean() || !g.at("applied").value())
      continue;
    Highlight h;
    h.name = g.has("gesture_name") ? g.at("gesture_name").as_string() : "";
    if (h.name.empty()) h.name = g.at("gesture_id").as_id();
    const io::JsonField range = g.at("frames");
    if (range.array_size(2) != 2) range.fail("[begin, end] frames");
    h.begin = static_cast<int>(std::max<std::int64_t>(0, range.at(std::size_t(0)).as_integer()));
    h.end = static_cast<int>(std::min<std::int64_t>(frames, range.at(std::size_t(1)).as_integer()));
    const io::JsonField joints = g.at("active_joints");
    for (std::size_t k = 0, nj = joints.array_size(motion::kJoints); k < nj; ++k) {
      const int j = motion::joint_index(joints.at(k).as_string());
      if (j < 0) joints.at(k).fail("an SMPL-X joint name");
      h.joints.push_back(j);
    }
    out.push_back(std::move(h));
  }
  return out;
}

std::vector<const Highlight*> active_at(const Scene& scene, int t) {
  std::vector<const Highlight*> out;
  for (const auto& h : scene.highlights)
    if (t >= h.begin && t < h.end) out.push_back(&h);
  return out;
}

}  // namespace sigcl::render
