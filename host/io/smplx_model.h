#pragma once
// The rest skeleton of a user's SMPL-X model file (e.g. SMPLX_NEUTRAL.npz), for BVH offsets: a
// file format, so io reads it and hands motion a RestSkeleton (motion never includes io).
#include <string>

#include "host/motion/rest_skeleton.h"

namespace sigcl::io {

// Joints = J_regressor · v_template: the regressor's first 55 rows. `bytes` is the whole file.
motion::RestSkeleton rest_skeleton_from_smplx_model(std::string bytes, const std::string& origin);
motion::RestSkeleton load_smplx_model_skeleton(const std::string& path);

}  // namespace sigcl::io
