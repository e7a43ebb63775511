#pragma once
// One DDIM update (docs/sampling.md: x0-prediction, no clipping), with optional fused noise.
#include "host/ops/noise.h"
#include "host/ops/row_layout.h"
#include "host/runtime/context.h"

namespace sigcl::ops {

// The scalars of one step, computed on the host (float64) once per iteration:
//   x_prev = c_x0 · x0_hat + c_xt · x_t + sigma · z.
struct DdimCoefficients {
  double c_x0 = 0;
  double c_xt = 0;
  double sigma = 0;
};

// From alpha_bar_t ∈ (0, 1), alpha_bar_prev ∈ (0, 1] (1 at the last iteration) and eta ≥ 0:
// sigma = eta · sqrt((1 − ab_prev)/(1 − ab_t)) · sqrt(1 − ab_t/ab_prev), k = sqrt(1 − ab_prev −
// sigma²), c_xt = k / sqrt(1 − ab_t), c_x0 = sqrt(ab_prev) − c_xt · sqrt(ab_t). Bad values throw
// InputError.
DdimCoefficients ddim_coefficients(double alpha_bar_t, double alpha_bar_prev, double eta);

// x_prev [B, W, C] = DDIM(x_t [B, W, C], x0_hat read through x0_layout with rows of C).
// x_prev may alias x_t. With coefficients.sigma > 0, `noise` must be given: z is drawn inline
// with exactly the keying of noise_normal (its stream is the iteration's, K − i).
void ddim_step(cl::Context& ctx, const cl::Buffer& x_t, const cl::Buffer& x0_hat,
               const RowLayout& x0_layout, const cl::Buffer& x_prev, int B, int W, int C,
               const DdimCoefficients& coefficients, const NoiseKey* noise = nullptr);

}  // namespace sigcl::ops
