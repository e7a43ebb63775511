#pragma once
// The SMPL-X rig of docs/design.md#features and the per-frame motion feature layout x_n.
#include <array>
#include <string>
#include <vector>

namespace sigcl::motion {

constexpr int kJoints = 55;                       // J
constexpr int kRot6d = 6;                         // channels per joint
constexpr int kRotChannels = kJoints * kRot6d;    // 6J = 330: the part JMI may edit
constexpr int kTransOffset = kRotChannels;        // root translation xyz
constexpr int kContactOffset = kRotChannels + 3;  // L-ankle, R-ankle, L-foot, R-foot
constexpr int kFeatures = kRotChannels + 3 + 4;   // C = 337
constexpr int kFps = 30;
// Joints whose contact flags fill the last 4 features, in that order (ankles, then feet).
constexpr std::array<int, 4> kContactJoints = {7, 8, 10, 11};
constexpr float kContactVelocity = 0.01f;  // metres per frame below which a foot is in contact

// smplx JOINT_NAMES[:55], in feature order.
const std::array<const char*, kJoints>& joint_names();
// Parent of each joint; -1 for the pelvis.
const std::array<int, kJoints>& joint_parents();
// Index of a joint by its exact name, or -1.
int joint_index(const std::string& name);

}  // namespace sigcl::motion
