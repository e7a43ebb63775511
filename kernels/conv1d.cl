// 1-D convolution with bias and optional fused SiLU: the audio encoder's Conv1d stack over the
// raw waveform (DESIGN §2 step 2). torch semantics: zero padding, any kernel, stride, channels.
//
// x [B, Cin, Lin] channels-first; w [Cout, Cin, K] (torch); bias [Cout]. Each work-item owns a
// register block of CONV_T consecutive output times × 8 output channels (float8 accumulators,
// explicit fma): per (ci, k) tap it loads CONV_T inputs and 8 weights for 8·CONV_T FMAs. Output
// [B, Cout, Lout] channels-first, or time-major y[out_offset + (b·Lout + t)·out_ld + co] (the
// last layer writes the transposed [B, N, d_audio] layout the model consumes, straight into c).

#ifndef CONV_T
#define CONV_T 4
#endif

__kernel void conv1d_block(const int Cin, const int Lin, const int Cout, const int K,
                           const int stride, const int pad, const int Lout, const int silu,
                           const int time_major, const int out_offset, const int out_ld,
                           __global const float* x, __global const float* w,
                           __global const float* bias, __global float* y) {
  const int t0 = get_global_id(0) * CONV_T, co0 = get_global_id(1) * 8, b = get_global_id(2);
  if (t0 >= Lout || co0 >= Cout) return;
  // Channels past Cout read the last one (in bounds) and are never stored.
  const int8 co = min((int8)(co0) + (int8)(0, 1, 2, 3, 4, 5, 6, 7), (int8)(Cout - 1));
  const int8 wbase = co * (Cin * K);
  const float8 b8 = (float8)(bias[co.s0], bias[co.s1], bias[co.s2], bias[co.s3], bias[co.s4],
                             bias[co.s5], bias[co.s6], bias[co.s7]);
  float8 acc[CONV_T];
  for (int j = 0; j < CONV_T; ++j) acc[j] = b8;

  for (int ci = 0; ci < Cin; ++ci) {
    __global const float* xrow = x + ((size_t)b * Cin + ci) * Lin;
    for (int k = 0; k < K; ++k) {
      const int o = ci * K + k;
      const float8 wv = (float8)(w[wbase.s0 + o], w[wbase.s1 + o], w[wbase.s2 + o],
                                 w[wbase.s3 + o], w[wbase.s4 + o], w[wbase.s5 + o],
                                 w[wbase.s6 + o], w[wbase.s7 + o]);
      const int p0 = t0 * stride + k - pad;
      for (int j = 0; j < CONV_T; ++j) {
        const int p = p0 + j * stride;
        const float xv = (p >= 0 && p < Lin) ? xrow[p] : 0.0f;
        acc[j] = fma((float8)(xv), wv, acc[j]);
      }
    }
  }

  for (int j = 0; j < CONV_T && t0 + j < Lout; ++j) {
    float8 v = acc[j];
    if (silu) v = v / (1.0f + exp(-v));
    const float vs[8] = {v.s0, v.s1, v.s2, v.s3, v.s4, v.s5, v.s6, v.s7};
    const int t = t0 + j;
    if (time_major) {
      __global float* yrow = y + out_offset + ((size_t)b * Lout + t) * out_ld + co0;
      if (co0 + 8 <= Cout)
        vstore8(v, 0, yrow);
      else
        for (int i = 0; co0 + i < Cout; ++i) yrow[i] = vs[i];
    } else {
      for (int i = 0; i < 8 && co0 + i < Cout; ++i)
        y[((size_t)b * Cout + co0 + i) * Lout + t] = vs[i];
    }
  }
}
