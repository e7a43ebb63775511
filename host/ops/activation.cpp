#include "host/ops/activation.h"

#include "host/ops/launch.h"

namespace sigcl::ops {
namespace {

void launch_activation(cl::Context& ctx, const char* op, const char* kernel, const cl::Buffer& x,
                       const cl::Buffer& y, int n, int x_offset, int y_offset) {
  require(n >= 0 && x_offset >= 0 && y_offset >= 0, op, "n and offsets must be ≥ 0");
  require_elements(op, "x", x, std::size_t(x_offset) + n);
  require_elements(op, "y", y, std::size_t(y_offset) + n);
  if (n == 0) return;
  cl::Kernel& k = ctx.cached_kernel("activation.cl", kernel);
  k.args(n, x, x_offset, y, y_offset);
  // Each work-item owns 8 elements (float8); 16 items per group keeps PoCL's tasks coarse.
  ctx.launch(k, cl::Range((std::size_t(n) + 7) / 8), cl::Range(16));
}

}  // namespace

void gelu(cl::Context& ctx, const cl::Buffer& x, const cl::Buffer& y, int n, int x_offset,
          int y_offset) {
  launch_activation(ctx, "gelu", "gelu_elements", x, y, n, x_offset, y_offset);
}

void silu(cl::Context& ctx, const cl::Buffer& x, const cl::Buffer& y, int n, int x_offset,
          int y_offset) {
  launch_activation(ctx, "silu", "silu_elements", x, y, n, x_offset, y_offset);
}

}  // namespace sigcl::ops
