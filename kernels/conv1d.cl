// 1-D convolution with bias and optional fused SiLU: the audio encoder's Conv1d stack over the raw
// waveform (docs/design.md#denoiser, step 2). torch semantics: zero padding, any kernel, stride,
// channels.
// @requires vec16.cl
//
// x [B, Cin, Lin] channels-first; w [Cout, Cin, K] (torch); bias [Cout]. The host first packs
// w and bias (conv1d_pack) into wp [Cin·K + 1, CoutP] — tap-major, the output channels
// contiguous and zero-padded to a multiple of CONV_CW, the bias as the last row — so the main
// kernel loads an item's weights of a tap with CONV_NV vload16s. Each work-item then owns a
// register block of CONV_T consecutive output times × CONV_CW = 16·CONV_NV output channels
// (float16 accumulators, explicit fma): per tap, CONV_T input loads and CONV_NV weight loads for
// 16·CONV_T·CONV_NV FMAs. (4 times × 16 channels, one weight load and four broadcasts per four
// FMAs, ran the paper's stack at ~50 GFLOP/s, 0.9 % of a 20-step generation.) Output
// [B, Cout, Lout] channels-first, or time-major y[out_offset + (b·Lout + t)·out_ld + co] (the
// last layer writes the transposed [B, N, d_audio] layout the model consumes, straight into c).

#ifndef CONV_T
#define CONV_T 6  // the host takes 3 where registers hold 8 floats (host/ops/conv1d.cpp)
#endif
#ifndef CONV_NV
#define CONV_NV 4  // the host takes fewer for layers of 32 channels or less, and for AVX2
#endif
#define CONV_CW (16 * CONV_NV)

// wp[(ci·K + k)·CoutP + co] = w[(co·Cin + ci)·K + k]; wp[Cin·K·CoutP + co] = bias[co]; zero
// for co ≥ Cout. Launched as (CoutP, Cin·K + 1).
__kernel void conv1d_pack(const int Cout, const int Cin, const int K, const int CoutP,
                          __global const float* w, __global const float* bias,
                          __global float* wp) {
  const int co = get_global_id(0), tap = get_global_id(1);
  if (co >= CoutP || tap > Cin * K) return;
  float v = 0.0f;
  if (co < Cout) v = tap == Cin * K ? bias[co] : w[(size_t)co * Cin * K + tap];
  wp[(size_t)tap * CoutP + co] = v;
}

__kernel void conv1d_block(const int Cin, const int Lin, const int Cout, const int K,
                           const int stride, const int pad, const int Lout, const int silu,
                           const int time_major, const int out_offset, const int out_ld,
                           const int CoutP, __global const float* x, __global const float* wp,
                           __global float* y) {
  const int t0 = get_global_id(0) * CONV_T, co0 = get_global_id(1) * CONV_CW, b = get_global_id(2);
  if (t0 >= Lout || co0 >= Cout) return;
  const int taps = Cin * K;
  float16 acc[CONV_T][CONV_NV];
#pragma unroll
  for (int u = 0; u < CONV_NV; ++u) {
    const float16 bias = vload16(u, wp + (size_t)taps * CoutP + co0);
#pragma unroll
    for (int j = 0; j < CONV_T; ++j) acc[j][u] = bias;
  }

  // Output times whose taps all fall inside the input need no bounds test.
  const int p_first = t0 * stride - pad, p_last = (t0 + CONV_T - 1) * stride + K - 1 - pad;
  const bool interior = p_first >= 0 && p_last < Lin;
  for (int ci = 0; ci < Cin; ++ci) {
    __global const float* xrow = x + ((size_t)b * Cin + ci) * Lin + p_first;
    __global const float* wrow = wp + (size_t)ci * K * CoutP + co0;
    for (int k = 0; k < K; ++k) {
      float16 wv[CONV_NV];
#pragma unroll
      for (int u = 0; u < CONV_NV; ++u) wv[u] = vload16(u, wrow + (size_t)k * CoutP);
#pragma unroll
      for (int j = 0; j < CONV_T; ++j) {
        const int p = p_first + j * stride + k;
        const float xv = (interior || (p >= 0 && p < Lin)) ? xrow[j * stride + k] : 0.0f;
#pragma unroll
        for (int u = 0; u < CONV_NV; ++u) acc[j][u] = fma((float16)(xv), wv[u], acc[j][u]);
      }
    }
  }

  for (int j = 0; j < CONV_T && t0 + j < Lout; ++j)
#pragma unroll
    for (int u = 0; u < CONV_NV; ++u) {
      const int c0 = co0 + 16 * u;
      if (c0 >= Cout) break;
      float16 v = acc[j][u];
      if (silu) v = v / (1.0f + exp(-v));
      const int t = t0 + j;
      if (time_major) {
        vec16_store(v, y + out_offset + ((size_t)b * Lout + t) * out_ld + c0, Cout - c0);
        continue;
      }
      float vs[16];
      vstore16(v, 0, vs);
      for (int i = 0; i < 16 && c0 + i < Cout; ++i) y[((size_t)b * Cout + c0 + i) * Lout + t] = vs[i];
    }
}
