#include "host/ops/normalize.h"

namespace sigcl::ops {
namespace {

void launch_affine(cl::Context& ctx, const char* name, const cl::Buffer& in,
                   const cl::Buffer& mean, const cl::Buffer& std, const cl::Buffer& out,
                   int rows, int C) {
  const int n = rows * C;
  cl::Kernel& k = ctx.cached_kernel("normalize.cl", name);
  k.args(n, C, in, mean, std, out);
  ctx.launch(k, cl::Range(n), cl::Range(256));
}

}  // namespace

void normalize(cl::Context& ctx, const cl::Buffer& x, const cl::Buffer& mean,
               const cl::Buffer& std, const cl::Buffer& y, int rows, int C) {
  launch_affine(ctx, "normalize_features", x, mean, std, y, rows, C);
}

void denormalize(cl::Context& ctx, const cl::Buffer& y, const cl::Buffer& mean,
                 const cl::Buffer& std, const cl::Buffer& x, int rows, int C) {
  launch_affine(ctx, "denormalize_features", y, mean, std, x, rows, C);
}

}  // namespace sigcl::ops
