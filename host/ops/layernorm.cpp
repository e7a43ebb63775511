#include "host/ops/layernorm.h"

#include "host/ops/launch.h"

namespace sigcl::ops {
namespace {

// Rows per work-group: each work-item owns a row, so this only sets how many rows one PoCL
// task runs (fewer, larger groups cost less scheduling).
constexpr std::size_t kRowsPerGroup = 4;

void launch_layernorm(cl::Context& ctx, const char* op, const cl::Buffer& x, const cl::Buffer* r,
                      const cl::Buffer& gamma, const cl::Buffer& beta, const cl::Buffer& out,
                      int rows, int D, float eps) {
  require_positive(op, "D", D);
  require(rows >= 0, op, "rows = " + std::to_string(rows) + ", expected ≥ 0");
  require(eps > 0, op, "eps must be > 0");
  const std::size_t n = std::size_t(rows) * D;
  require_elements(op, "x", x, n);
  if (r) require_elements(op, "r", *r, n);
  require_elements(op, "gamma", gamma, D);
  require_elements(op, "beta", beta, D);
  require_elements(op, "out", out, n);
  if (rows == 0) return;
  cl::Kernel& k = ctx.cached_kernel("layernorm.cl", "layernorm_rows");
  k.args(rows, D, eps, r ? 1 : 0, x, r ? *r : x, gamma, beta, out);
  ctx.launch(k, cl::Range(rows), cl::Range(kRowsPerGroup));
}

}  // namespace

void layernorm(cl::Context& ctx, const cl::Buffer& x, const cl::Buffer& gamma,
               const cl::Buffer& beta, const cl::Buffer& out, int rows, int D, float eps) {
  launch_layernorm(ctx, "layernorm", x, nullptr, gamma, beta, out, rows, D, eps);
}

void add_layernorm(cl::Context& ctx, const cl::Buffer& x, const cl::Buffer& r,
                   const cl::Buffer& gamma, const cl::Buffer& beta, const cl::Buffer& out, int rows,
                   int D, float eps) {
  launch_layernorm(ctx, "add_layernorm", x, &r, gamma, beta, out, rows, D, eps);
}

}  // namespace sigcl::ops
