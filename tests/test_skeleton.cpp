#include <catch2/catch.hpp>

#include "host/motion/skeleton.h"

using namespace sigcl::motion;

TEST_CASE("the SMPL-X rig is a tree in topological order with the design's joints", "[motion]") {
  const auto& parents = joint_parents();
  CHECK(parents[0] == -1);
  for (int j = 1; j < kJoints; ++j) {
    CHECK(parents[j] >= 0);
    CHECK(parents[j] < j);  // parents come first, so one forward pass computes world transforms
  }
  CHECK(kFeatures == 337);
  CHECK(joint_index("left_wrist") == 20);
  CHECK(joint_index("right_thumb3") == 54);
  CHECK(joint_index("jaw") == 22);
  CHECK(joint_index("no_such_joint") == -1);
  // Hand chains hang off the wrists: index1 of each hand is a child of its wrist.
  CHECK(parents[joint_index("left_index1")] == joint_index("left_wrist"));
  CHECK(parents[joint_index("right_index1")] == joint_index("right_wrist"));
  CHECK(std::string(joint_names()[kContactJoints[0]]) == "left_ankle");
  CHECK(std::string(joint_names()[kContactJoints[1]]) == "right_ankle");
  CHECK(std::string(joint_names()[kContactJoints[2]]) == "left_foot");
  CHECK(std::string(joint_names()[kContactJoints[3]]) == "right_foot");
}
