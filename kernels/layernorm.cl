// LayerNorm over the last dimension (torch.nn.LayerNorm: biased variance, eps inside the root),
// optionally of a residual sum (the post-LN encoder layer: out = LN(x + r)).
//
// One work-item per row, explicit float16 over the row (13% faster than float8 on PoCL/AVX-512)
// and three passes (sum, centred sum of squares, write): the row (2 KiB at d_model = 512) stays
// in L1, and the two-pass variance keeps full precision where the row mean is large. Local
// memory and barriers are slow on PoCL, which is why there is no work-group reduction.

inline float ln_hsum16(float16 v) {
  const float8 t = v.lo + v.hi;
  const float4 s = t.lo + t.hi;
  return (s.x + s.y) + (s.z + s.w);
}

// add != 0: out = LN(x + r); the sum goes to `out` first (out may alias x, not r).
// add == 0: out = LN(x); r is not read (out may alias x).
__kernel void layernorm_rows(const int rows, const int D, const float eps, const int add,
                             __global const float* x, __global const float* r,
                             __global const float* gamma, __global const float* beta,
                             __global float* out) {
  const int row = get_global_id(0);
  if (row >= rows) return;
  const size_t base = (size_t)row * D;
  __global const float* xr = x + base;
  __global float* o = out + base;
  const int D16 = D & ~15;

  float16 acc = 0.0f;
  float tail = 0.0f;
  if (add) {
    __global const float* rr = r + base;
    for (int c = 0; c < D16; c += 16) {
      const float16 t = vload16(0, xr + c) + vload16(0, rr + c);
      vstore16(t, 0, o + c);
      acc += t;
    }
    for (int c = D16; c < D; ++c) {
      const float t = xr[c] + rr[c];
      o[c] = t;
      tail += t;
    }
  } else {
    for (int c = 0; c < D16; c += 16) acc += vload16(0, xr + c);
    for (int c = D16; c < D; ++c) tail += xr[c];
  }
  __global const float* s = add ? (__global const float*)o : xr;
  const float mean = (ln_hsum16(acc) + tail) / (float)D;

  float16 sq = 0.0f;
  float sq_tail = 0.0f;
  for (int c = 0; c < D16; c += 16) {
    const float16 d = vload16(0, s + c) - mean;
    sq = fma(d, d, sq);
  }
  for (int c = D16; c < D; ++c) {
    const float d = s[c] - mean;
    sq_tail = fma(d, d, sq_tail);
  }
  const float inv = 1.0f / sqrt((ln_hsum16(sq) + sq_tail) / (float)D + eps);

  for (int c = 0; c < D16; c += 16)
    vstore16(fma((vload16(0, s + c) - mean) * inv, vload16(0, gamma + c), vload16(0, beta + c)), 0,
            o + c);
  for (int c = D16; c < D; ++c) o[c] = fma((s[c] - mean) * inv, gamma[c], beta[c]);
}
