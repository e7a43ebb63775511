#pragma once
// The cosine noise schedule, ddimK respacing and the per-iteration DDIM coefficients
// (docs/sampling.md). Host-side float64; the device receives the coefficients as scalars.
#include <vector>

namespace sigcl::sampler {

// alpha_bar[t] for t in [0, T): the cumulative product of (1 − beta) of the cosine schedule.
std::vector<double> cosine_alpha_bar(int T);

// The K kept timesteps τ_0 < … < τ_{K−1} of `ddimK` respacing (integer stride when one gives
// exactly K steps, else guided-diffusion's fractional rule). Throws InputError unless 1 ≤ K ≤ T.
std::vector<int> respaced_timesteps(int T, int K);

// What one DDIM iteration needs, for the update of docs/sampling.md.
struct DdimCoefficients {
  int timestep = 0;       // τ_i: the index the network receives
  double alpha_bar_t = 0;
  double alpha_bar_prev = 1;
  double sigma = 0;       // eta-scaled noise level (0 at the last iteration)
  // x_prev = c_x0 · x0_hat + c_eps · eps + sigma · z, eps = (x_t · r_t − x0_hat) · r_eps
  double sqrt_alpha_bar_prev = 1;
  double c_eps = 0;          // sqrt(1 − alpha_bar_prev − sigma²)
  double inv_sqrt_alpha_bar_t = 1;   // 1/sqrt(alpha_bar_t)
  double inv_sqrt_recip_m1 = 0;      // 1/sqrt(1/alpha_bar_t − 1)
  int noise_stream = 0;   // Philox stream of z (K − i), 0 when sigma = 0
};

// Iterations in execution order (i = K−1 … 0).
std::vector<DdimCoefficients> ddim_plan(int T, int K, double eta);

}  // namespace sigcl::sampler
