// @requires philox.cl
// The DDIM update of docs/sampling.md (x0-prediction, no clipping), folded on the host into
//   x_prev = c_x0 · x0_hat + c_xt · x_t + sigma · z
// with c_xt = k / sqrt(1 − ab_t), c_x0 = sqrt(ab_prev) − k · sqrt(ab_t) / sqrt(1 − ab_t),
// k = sqrt(1 − ab_prev − sigma²): the same update as eps = (x_t/sqrt(ab_t) − x0)/sqrt(1/ab_t − 1),
// without the large intermediate x_t / sqrt(ab_t) of the first steps.
// x_t and x_prev are [B, n = W·C]; x0_hat window b, frame f is row b·x0_rpw + x0_roff + f of C
// floats (so it is read straight from a GEMM output that still has token rows). x_prev may
// alias x_t: every element is read before it is written, by the same work-item.

// sigma = 0 (eta = 0, and always at the last step): one element per work-item.
__kernel void ddim_step_plain(const int n, const int C, const float c_x0, const float c_xt,
                              __global const float* x_t, __global const float* x0_hat,
                              const int x0_rpw, const int x0_roff, __global float* x_prev) {
  const int e = get_global_id(0), b = get_global_id(1);
  if (e >= n) return;
  const size_t i = (size_t)b * n + e;
  const float x0 = x0_hat[((size_t)b * x0_rpw + x0_roff) * C + e];
  x_prev[i] = fma(c_x0, x0, c_xt * x_t[i]);
}

// sigma > 0: z drawn inline from stream `stream` with the keying of noise_normal_windows (the
// same numbers), 64 elements per work-item.
__kernel void ddim_step_noisy(const int n, const int C, const float c_x0, const float c_xt,
                              const float sigma, const uint stream, const uint2 key,
                              __global const int* window_index, __global const int* utterance_id,
                              __global const float* x_t, __global const float* x0_hat,
                              const int x0_rpw, const int x0_roff, __global float* x_prev) {
  const int g = get_global_id(0), b = get_global_id(1);
  const int e0 = g * 64;
  if (e0 >= n) return;
  const philox_normals64_t z =
      philox_normals64(g * 16, (uint)window_index[b], (uint)utterance_id[b], stream, key);
  __global const float* xt = x_t + (size_t)b * n + e0;
  __global const float* x0 = x0_hat + ((size_t)b * x0_rpw + x0_roff) * C + e0;
  __global float* xp = x_prev + (size_t)b * n + e0;
  if (e0 + 64 <= n) {
    for (int k = 0; k < 4; ++k)
      vstore16(fma(c_x0, vload16(k, x0), fma(c_xt, vload16(k, xt), sigma * z.v[k])), k, xp);
  } else {
    for (int i = 0; e0 + i < n; ++i)
      xp[i] = fma(c_x0, x0[i], fma(c_xt, xt[i], sigma * philox_normals64_at(&z, i)));
  }
}
