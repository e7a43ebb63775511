// The false positive of Oclgrind 21.10's uninitialized-value check on layernorm_rows
// (docs/oclgrind.md): k_halves sums a float16 through .lo/.hi, k_components through named
// components. Unoptimised (-cl-opt-disable), `oclgrind --uninitialized` reports "Controlflow
// depends on uninitialized value" at the fma of k_halves only; both write the same numbers.
inline float hsum_halves(float16 v) {
  const float8 t = v.lo + v.hi;
  const float4 s = t.lo + t.hi;
  return (s.x + s.y) + (s.z + s.w);
}
inline float hsum_components(float16 v) {
  const float8 t = (float8)(v.s0, v.s1, v.s2, v.s3, v.s4, v.s5, v.s6, v.s7) +
                   (float8)(v.s8, v.s9, v.sa, v.sb, v.sc, v.sd, v.se, v.sf);
  const float4 s = (float4)(t.s0, t.s1, t.s2, t.s3) + (float4)(t.s4, t.s5, t.s6, t.s7);
  return (s.x + s.y) + (s.z + s.w);
}
#define CENTRED_SQUARES(NAME, HSUM)                                     \
  __kernel void NAME(__global const float* in, __global float* out) {   \
    const float16 x = vload16(0, in);                                   \
    const float16 d = x - HSUM(x) / 16.0f;                              \
    vstore16(fma(d, d, (float16)(0.0f)), 0, out);                       \
  }
CENTRED_SQUARES(k_halves, hsum_halves)
CENTRED_SQUARES(k_components, hsum_components)
