// 1-D convolution with bias and optional fused SiLU: the audio encoder's Conv1d stack over the raw
// waveform (docs/design.md#denoiser, step 2). torch semantics: zero padding, any kernel, stride,
// channels.
//
// x [B, Cin, Lin] channels-first; w [Cout, Cin, K] (torch); bias [Cout]. The host first packs
// w and bias (conv1d_pack) into wp [Cin·K + 1, Cout16] — tap-major, the output channels
// contiguous and zero-padded to a multiple of 16, the bias as the last row — so the main kernel
// loads 16 channels' weights of a tap with one vload16. Each work-item then owns a register
// block of CONV_T consecutive output times × 16 output channels (float16 accumulators,
// explicit fma): per tap, CONV_T input loads and one weight load for 16·CONV_T FMAs. Output
// [B, Cout, Lout] channels-first, or time-major y[out_offset + (b·Lout + t)·out_ld + co] (the
// last layer writes the transposed [B, N, d_audio] layout the model consumes, straight into c).

#ifndef CONV_T
#define CONV_T 4
#endif

// wp[(ci·K + k)·Cout16 + co] = w[(co·Cin + ci)·K + k]; wp[Cin·K·Cout16 + co] = bias[co]; zero
// for co ≥ Cout. Launched as (Cout16, Cin·K + 1).
__kernel void conv1d_pack(const int Cout, const int Cin, const int K, const int Cout16,
                          __global const float* w, __global const float* bias,
                          __global float* wp) {
  const int co = get_global_id(0), tap = get_global_id(1);
  if (co >= Cout16 || tap > Cin * K) return;
  float v = 0.0f;
  if (co < Cout) v = tap == Cin * K ? bias[co] : w[(size_t)co * Cin * K + tap];
  wp[(size_t)tap * Cout16 + co] = v;
}

__kernel void conv1d_block(const int Cin, const int Lin, const int Cout, const int K,
                           const int stride, const int pad, const int Lout, const int silu,
                           const int time_major, const int out_offset, const int out_ld,
                           const int Cout16, __global const float* x, __global const float* wp,
                           __global float* y) {
  const int t0 = get_global_id(0) * CONV_T, co0 = get_global_id(1) * 16, b = get_global_id(2);
  if (t0 >= Lout || co0 >= Cout) return;
  const int taps = Cin * K;
  float16 acc[CONV_T];
  const float16 bias = vload16(0, wp + (size_t)taps * Cout16 + co0);
  for (int j = 0; j < CONV_T; ++j) acc[j] = bias;

  // Output times whose taps all fall inside the input need no bounds test.
  const int p_first = t0 * stride - pad, p_last = (t0 + CONV_T - 1) * stride + K - 1 - pad;
  const bool interior = p_first >= 0 && p_last < Lin;
  for (int ci = 0; ci < Cin; ++ci) {
    __global const float* xrow = x + ((size_t)b * Cin + ci) * Lin + p_first;
    __global const float* wrow = wp + (size_t)ci * K * Cout16 + co0;
    for (int k = 0; k < K; ++k) {
      const float16 wv = vload16(0, wrow + (size_t)k * Cout16);
      if (interior) {
        for (int j = 0; j < CONV_T; ++j) acc[j] = fma((float16)(xrow[j * stride + k]), wv, acc[j]);
      } else {
        for (int j = 0; j < CONV_T; ++j) {
          const int p = p_first + j * stride + k;
          const float xv = (p >= 0 && p < Lin) ? xrow[j * stride + k] : 0.0f;
          acc[j] = fma((float16)(xv), wv, acc[j]);
        }
      }
    }
  }

  for (int j = 0; j < CONV_T && t0 + j < Lout; ++j) {
    float16 v = acc[j];
    if (silu) v = v / (1.0f + exp(-v));
    const int t = t0 + j;
    if (time_major && co0 + 16 <= Cout) {
      vstore16(v, 0, y + out_offset + ((size_t)b * Lout + t) * out_ld + co0);
      continue;
    }
    float vs[16];
    vstore16(v, 0, vs);
    for (int i = 0; i < 16 && co0 + i < Cout; ++i) {
      const size_t o = time_major ? out_offset + ((size_t)b * Lout + t) * out_ld + co0 + i
                                  : ((size_t)b * Cout + co0 + i) * Lout + t;
      y[o] = vs[i];
    }
  }
}
