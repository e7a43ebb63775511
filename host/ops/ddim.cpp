#include "host/ops/ddim.h"

#include <algorithm>
#include <cmath>

#include "host/ops/launch.h"
#include "host/ops/philox_host.h"

namespace sigcl::ops {

DdimCoefficients ddim_coefficients(double ab_t, double ab_prev, double eta) {
  const char* op = "ddim_coefficients";
  require(ab_t > 0 && ab_t < 1, op,
          "alpha_bar_t = " + std::to_string(ab_t) + ", expected in (0, 1)");
  require(ab_prev > 0 && ab_prev <= 1, op,
          "alpha_bar_prev = " + std::to_string(ab_prev) + ", expected in (0, 1]");
  require(eta >= 0, op, "eta = " + std::to_string(eta) + ", expected ≥ 0");
  DdimCoefficients c;
  const double ratio = std::max(0.0, 1.0 - ab_t / ab_prev);
  c.sigma = eta * std::sqrt((1.0 - ab_prev) / (1.0 - ab_t)) * std::sqrt(ratio);
  // Rounding can leave 1 − ab_prev − sigma² a hair below zero when eta is large.
  const double k = std::sqrt(std::max(0.0, 1.0 - ab_prev - c.sigma * c.sigma));
  c.c_xt = k / std::sqrt(1.0 - ab_t);
  c.c_x0 = std::sqrt(ab_prev) - c.c_xt * std::sqrt(ab_t);
  return c;
}

void ddim_step(cl::Context& ctx, const cl::Buffer& x_t, const cl::Buffer& x0_hat,
               const RowLayout& x0_layout, const cl::Buffer& x_prev, int B, int W, int C,
               const DdimCoefficients& co, const NoiseKey* noise) {
  const char* op = "ddim_step";
  require(B >= 0 && W >= 0 && C >= 0, op, "B, W and C must be ≥ 0");
  if (B == 0 || W == 0 || C == 0) return;
  require(co.sigma >= 0, op, "sigma must be ≥ 0");
  require_layout(op, "x0_hat", x0_layout, W);
  const int n = W * C;
  require_elements(op, "x_t", x_t, std::size_t(B) * n);
  require_elements(op, "x_prev", x_prev, std::size_t(B) * n);
  require_elements(op, "x0_hat", x0_hat, std::size_t(x0_layout.rows(B)) * C);
  const float c_x0 = float(co.c_x0), c_xt = float(co.c_xt), sigma = float(co.sigma);
  if (sigma == 0.0f) {
    cl::Kernel& k = ctx.cached_kernel("ddim.cl", "ddim_step_plain");
    k.args(n, C, c_x0, c_xt, x_t, x0_hat, x0_layout.rows_per_window, x0_layout.row_offset, x_prev);
    ctx.launch(k, cl::Range(n, B), cl::Range(256, 1));
    return;
  }
  require(noise != nullptr, op, "sigma > 0 needs a noise key");
  require_noise_key(op, *noise, B);
  const PhiloxKey pk = philox_key(noise->seed);
  const cl_uint2 key = {{pk[0], pk[1]}};
  cl::Kernel& k = ctx.cached_kernel("ddim.cl", "ddim_step_noisy");
  k.args(n, C, c_x0, c_xt, sigma, noise->stream, key, *noise->window_index, *noise->utterance_id,
         x_t, x0_hat, x0_layout.rows_per_window, x0_layout.row_offset, x_prev);
  const std::size_t items = (std::size_t(n) + kNoiseElementsPerItem - 1) / kNoiseElementsPerItem;
  ctx.launch(k, cl::Range(items, B), cl::Range(items_local(ctx.device(), 8), 1));
}

}  // namespace sigcl::ops
