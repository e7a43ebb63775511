#pragma once
// Elementwise GELU (exact, erf) and SiLU where the GEMM epilogue does not fuse them.
#include "host/runtime/context.h"

namespace sigcl::ops {

// y[y_offset + i] = gelu(x[x_offset + i]) for i < n; in place when y is x with equal offsets.
void gelu(cl::Context& ctx, const cl::Buffer& x, const cl::Buffer& y, int n, int x_offset = 0,
          int y_offset = 0);
// y = x · sigmoid(x), same conventions.
void silu(cl::Context& ctx, const cl::Buffer& x, const cl::Buffer& y, int n, int x_offset = 0,
          int y_offset = 0);

}  // namespace sigcl::ops
