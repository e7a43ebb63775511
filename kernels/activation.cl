// Elementwise activations for the places the GEMM epilogue does not cover.
// @requires erf.cl
//
// Eight elements per work-item in float8: PoCL's scalar erf/exp are out-of-line library calls
// that keep its work-item loop scalar (erf measured 52 ns per element, its float8 form 5 ns),
// while exp on float8 is its vectorised form. erf is our own (erf.cl), 0.5 ns per element.

// y = gelu(x) = x · Φ(x) = 0.5 · x · (1 + erf(x / √2)) (torch.nn.GELU() default).
inline __attribute__((always_inline)) float8 act_gelu8(float8 v) {
  return 0.5f * v * (1.0f + sigcl_erf8(v * M_SQRT1_2_F));
}

// y = silu(x) = x · sigmoid(x).
inline __attribute__((always_inline)) float8 act_silu8(float8 v) { return v / (1.0f + exp(-v)); }

// The 8 elements of work-item i: a full vector, or the guarded tail at the end of the range.
#define ACT_KERNEL(name, f)                                                                   \
  __kernel void name(const int n, __global const float* x, const int x_offset,               \
                     __global float* y, const int y_offset) {                                \
    const int i = get_global_id(0) * 8;                                                       \
    if (i >= n) return;                                                                       \
    __global const float* xs = x + x_offset + i;                                              \
    __global float* ys = y + y_offset + i;                                                    \
    if (i + 8 <= n) {                                                                         \
      vstore8(f(vload8(0, xs)), 0, ys);                                                       \
    } else {                                                                                  \
      float v[8] = {0, 0, 0, 0, 0, 0, 0, 0};                                                  \
      for (int k = 0; i + k < n; ++k) v[k] = xs[k];                                           \
      vstore8(f(vload8(0, v)), 0, v);                                                         \
      for (int k = 0; i + k < n; ++k) ys[k] = v[k];                                           \
    }                                                                                         \
  }

ACT_KERNEL(gelu_elements, act_gelu8)
ACT_KERNEL(silu_elements, act_silu8)
