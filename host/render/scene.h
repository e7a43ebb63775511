#pragma once
// What a render shows: the motion as world joint positions (forward kinematics on the rest
// skeleton), and the injected gestures read from `sigcl generate`'s JSON summary.
#include <string>
#include <vector>

#include "host/motion/rest_skeleton.h"
#include "host/motion/smplx_pose.h"

namespace sigcl::render {

// One gesture of the summary's "gestures" list that JMI applied.
struct Highlight {
  std::string name;         // gesture_name, else gesture_id
  int begin = 0, end = 0;   // frames [begin, end) of the tag interval
  std::vector<int> joints;  // active joint indices
};

struct Scene {
  int frames = 0;
  double fps = 0;
  std::vector<motion::Vec3> positions;  // [frames, 55], metres, SMPL-X axes
  std::vector<Highlight> highlights;
  std::string title;  // for captions: the npz's file name
};

// A BEAT2 .npz as generate writes it (poses, trans, mocap_frame_rate), checked.
struct MotionFile {
  motion::PoseTrack track;
  double fps = 0;
  std::string path;
};
MotionFile load_motion(const std::string& npz_path);

// The motion posed on `skeleton`, without highlights.
Scene make_scene(const MotionFile& motion, const motion::RestSkeleton& skeleton);

// The summary's applied gestures; InputError naming the file and field when it is not a
// summary of this motion (its "frames" differ from the scene's, a joint name is unknown).
std::vector<Highlight> load_highlights(const std::string& summary_path, int frames);

// The highlights whose interval holds frame `t`.
std::vector<const Highlight*> active_at(const Scene& scene, int t);

}  // namespace sigcl::render
