#pragma once
// Where the 55 SMPL-X joints sit in the rest (T-)pose, in metres: what a BVH needs for its bone
// offsets. From the table committed in data/ (compiled in), or from a user's SMPL-X model file.
#include <array>
#include <string>

#include "host/motion/rotation.h"
#include "host/motion/skeleton.h"

namespace sigcl::motion {

struct RestSkeleton {
  std::array<Vec3, kJoints> joints{};  // world positions, SMPL-X frame (+Y up, +Z forward)
  std::string source;                  // where they came from, for messages and file headers
};

// data/smplx_neutral_joints.csv: `index,name,parent,x,y,z` rows, '#' comments. Names and parents
// must match docs/design.md#features exactly.
RestSkeleton parse_rest_skeleton_csv(const std::string& text, const std::string& origin);
// The compiled-in neutral table (see the source notes in data/smplx_neutral_joints.csv).
const RestSkeleton& neutral_rest_skeleton();
// A user's SMPL-X model file: host/io/smplx_model.h.

}  // namespace sigcl::motion
