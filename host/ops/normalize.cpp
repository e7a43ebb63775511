#include "host/ops/normalize.h"

#include "host/ops/launch.h"

namespace sigcl::ops {
namespace {

void launch_affine(cl::Context& ctx, const char* name, const cl::Buffer& in, const cl::Buffer& mean,
                   const cl::Buffer& std, const cl::Buffer& out, int rows, int C) {
  if (rows <= 0 || C <= 0) return;
  cl::Kernel& k = ctx.cached_kernel("normalize.cl", name);
  k.args(rows, C, in, mean, std, out);
  launch_cols_rows(ctx, k, C, rows);
}

}  // namespace

void normalize(cl::Context& ctx, const cl::Buffer& x, const cl::Buffer& mean, const cl::Buffer& std,
               const cl::Buffer& y, int rows, int C) {
  launch_affine(ctx, "normalize_features", x, mean, std, y, rows, C);
}

void denormalize(cl::Context& ctx, const cl::Buffer& y, const cl::Buffer& mean,
                 const cl::Buffer& std, const cl::Buffer& x, int rows, int C) {
  launch_affine(ctx, "denormalize_features", y, mean, std, x, rows, C);
}

}  // namespace sigcl::ops
