// Epilogue helpers shared by the GEMM kernels: the activation codes the host passes as `act`.
// @requires erf.cl
#define GEMM_ACT_NONE 0
#define GEMM_ACT_GELU 1  // exact GELU, x·Φ(x) with erf (erf.cl; torch's default, not the tanh form)
#define GEMM_ACT_SILU 2

float gemm_activate(float v, int act) {
  if (act == GEMM_ACT_GELU) return 0.5f * v * (1.0f + sigcl_erf(v * M_SQRT1_2_F));
  if (act == GEMM_ACT_SILU) return v / (1.0f + exp(-v));
  return v;
}

inline __attribute__((always_inline)) float16 gemm_activate16(float16 v, int act) {
  if (act == GEMM_ACT_GELU) return 0.5f * v * (1.0f + sigcl_erf16(v * M_SQRT1_2_F));
  if (act == GEMM_ACT_SILU) return v / (1.0f + exp(-v));
  return v;
}
