// A helper file (no kernels): erf in fp32 for the exact GELU, at the vector widths its users
// work in (float8 in activation.cl, float16 in the GEMM epilogues). PoCL's own erf is a long
// piecewise evaluation called out of line (its float16 form costs ~150 cycles per vector; in the
// FF1 GEMM's epilogue that was 30 % of the GEMM's time); this is ~20 FMAs, one division and
// one exp.
//
// erf(z) to ~1.4e-7 absolute in fp32 (2 ulp near |z| = 1):
//   |z| < 1:  z · P(z²), P a degree-6 least-squares fit of erf(z)/z over w = z² ∈ [0, 1]
//             (fit error 1.2e-9);
//   |z| ≥ 1:  ±(1 − exp(−z²) · Q(t)), t = 1/(1 + |z|/2), Q a degree-7 least-squares fit of
//             erfc(z)·exp(z²) over z ∈ [1, 4] (fit error 2e-10); |z| is clamped to 4, where
//             erfc(4) = 1.5e-8 already rounds 1 − erfc to 1.
// (numpy.polyfit in float64 on 3000 Chebyshev nodes / 6000 uniform points, rounded to fp32.)
#define SIGCL_ERF(type, name)                                    \
  inline __attribute__((always_inline)) type name(type z) {      \
    const type w = z * z;                                        \
    type p = fma(w, 0x1.4a9db8p-14f, -0x1.a46b52p-11f);          \
    p = fma(w, p, 0x1.54163ap-8f);                               \
    p = fma(w, p, -0x1.b7fb3ap-6f);                              \
    p = fma(w, p, 0x1.ce2d18p-4f);                               \
    p = fma(w, p, -0x1.81273ep-2f);                              \
    p = fma(w, p, 0x1.20dd74p+0f);                               \
    const type near0 = z * p;                                    \
    const type a = fmin(fabs(z), 4.0f);                          \
    const type t = 1.0f / fma(0.5f, a, 1.0f);                    \
    type q = fma(t, 0x1.ec2572p-4f, -0x1.e5817ap-2f);            \
    q = fma(t, q, 0x1.22b392p-1f);                               \
    q = fma(t, q, -0x1.b7fc4cp-4f);                              \
    q = fma(t, q, 0x1.661958p-2f);                               \
    q = fma(t, q, 0x1.0957e6p-2f);                               \
    q = fma(t, q, 0x1.23d810p-2f);                               \
    q = fma(t, q, -0x1.507d82p-13f);                             \
    const type far = copysign(1.0f - exp(-(a * a)) * q, z);      \
    return select(near0, far, fabs(z) >= 1.0f);                  \
  }

SIGCL_ERF(float, sigcl_erf)
SIGCL_ERF(float8, sigcl_erf8)
SIGCL_ERF(float16, sigcl_erf16)
#undef SIGCL_ERF
