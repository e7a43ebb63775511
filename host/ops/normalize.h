#pragma once
// Normalise / denormalise motion features with motion_mean / motion_std [C]
// (docs/design.md#features).
#include "host/runtime/context.h"

namespace sigcl::ops {

// y = (x − mean) / std over rows × C (x may alias y).
void normalize(cl::Context& ctx, const cl::Buffer& x, const cl::Buffer& mean, const cl::Buffer& std,
               const cl::Buffer& y, int rows, int C);
// x = y · std + mean (y may alias x).
void denormalize(cl::Context& ctx, const cl::Buffer& y, const cl::Buffer& mean,
                 const cl::Buffer& std, const cl::Buffer& x, int rows, int C);

}  // namespace sigcl::ops
