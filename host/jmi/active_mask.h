#pragma once
// The active-joint mask M_m of a gesture clip (docs/design.md#active-mask, docs/sampling.md "JMI"):
// the joints that move enough to carry the gesture, plus their parents.
#include <array>
#include <vector>

#include "host/motion/skeleton.h"

namespace sigcl::jmi {

struct ActiveMaskParams {
  double rho = 0.2;      // ρ: active when v_j >= ρ · max_j v_j ...
  double v_min = 1e-4;   // ... and v_j >= v_min
  int parent_depth = 1;  // ancestors added per active joint
};

struct ActiveMask {
  std::array<bool, motion::kJoints> active{};       // M_m: edit this joint's 6 channels
  std::array<bool, motion::kJoints> as_ancestor{};  // active only because a descendant is
  std::array<double, motion::kJoints>
      variance{};  // v_j: Σ over its 6 channels of the temporal variance
  int count() const;
};

// Throws InputError when ρ is outside [0, 1], v_min is negative or not finite, or the depth
// is negative.
void validate(const ActiveMaskParams& params);

// `rot6d` is the raw (un-normalised) clip [n_frames, 330]; variances are population (ddof 0).
ActiveMask compute_active_mask(const std::vector<float>& rot6d, int n_frames,
                               const ActiveMaskParams& params = {});

// A bank's manual mask (joint indices): exactly those joints, no ancestors; variances reported.
ActiveMask manual_mask(const std::vector<int>& joints, const std::vector<float>& rot6d,
                       int n_frames);

}  // namespace sigcl::jmi
