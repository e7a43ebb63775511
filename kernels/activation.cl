// Elementwise activations for the places the GEMM epilogue does not cover.
//
// Eight elements per work-item in float8: PoCL's scalar erf/exp are out-of-line library calls
// that keep its work-item loop scalar (erf measured 52 ns per element, its float8 form 5 ns),
// while exp on float8 is its vectorised form. erf is our own (below), 0.5 ns per element.

// erf(z) to ~1.4e-7 absolute in fp32 (2 ulp near |z| = 1), for the exact GELU:
//   |z| < 1:  z · P(z²), P a degree-6 least-squares fit of erf(z)/z over w = z² ∈ [0, 1]
//             (fit error 1.2e-9);
//   |z| ≥ 1:  ±(1 − exp(−z²) · Q(t)), t = 1/(1 + |z|/2), Q a degree-7 least-squares fit of
//             erfc(z)·exp(z²) over z ∈ [1, 4] (fit error 2e-10); |z| is clamped to 4, where
//             erfc(4) = 1.5e-8 already rounds 1 − erfc to 1.
// (numpy.polyfit in float64 on 3000 Chebyshev nodes / 6000 uniform points, rounded to fp32.)
inline __attribute__((always_inline)) float8 act_erf8(float8 z) {
  const float8 w = z * z;
  float8 p = fma(w, 0x1.4a9db8p-14f, -0x1.a46b52p-11f);
  p = fma(w, p, 0x1.54163ap-8f);
  p = fma(w, p, -0x1.b7fb3ap-6f);
  p = fma(w, p, 0x1.ce2d18p-4f);
  p = fma(w, p, -0x1.81273ep-2f);
  p = fma(w, p, 0x1.20dd74p+0f);
  const float8 near0 = z * p;

  const float8 a = fmin(fabs(z), 4.0f);
  const float8 t = 1.0f / fma(0.5f, a, 1.0f);
  float8 q = fma(t, 0x1.ec2572p-4f, -0x1.e5817ap-2f);
  q = fma(t, q, 0x1.22b392p-1f);
  q = fma(t, q, -0x1.b7fc4cp-4f);
  q = fma(t, q, 0x1.661958p-2f);
  q = fma(t, q, 0x1.0957e6p-2f);
  q = fma(t, q, 0x1.23d810p-2f);
  q = fma(t, q, -0x1.507d82p-13f);
  const float8 far = copysign(1.0f - exp(-(a * a)) * q, z);
  return select(near0, far, fabs(z) >= 1.0f);
}

// y = gelu(x) = x · Φ(x) = 0.5 · x · (1 + erf(x / √2)) (torch.nn.GELU() default).
inline __attribute__((always_inline)) float8 act_gelu8(float8 v) {
  return 0.5f * v * (1.0f + act_erf8(v * M_SQRT1_2_F));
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
