// Device peak probes (clpeak style) for the ops harness: fp32 FMA throughput and copy bandwidth.

// PEAK_CHAINS independent float16 FMA chains per work-item: enough to cover FMA latency on
// wide-vector CPUs and plenty of parallel work on GPUs, PEAK_CHAINS · 16 lanes · 2 flops per
// iteration. The host gives 8 where registers hold 16 floats (8 zmm chains for AVX-512's 2
// ports × 4 cycles) and 6 where they hold 8: AVX2's 16 ymm registers fit 12 chains and the
// multiplier, where 8 chains (16 ymm + 2) spilled and read a third below the FMA peak.
#ifndef PEAK_CHAINS
#define PEAK_CHAINS 8
#endif
__kernel void peak_fma(const int iterations, const float a, __global float* out) {
  const float s = (float)get_global_id(0) * 1e-7f;
  const float16 b = (float16)(a);
  float16 x[PEAK_CHAINS];
#pragma unroll
  for (int c = 0; c < PEAK_CHAINS; ++c) x[c] = (float16)(s + 1e-3f * (float)c);
  for (int i = 0; i < iterations; ++i)
#pragma unroll
    for (int c = 0; c < PEAK_CHAINS; ++c) x[c] = fma(x[c], b, b);
  float16 r = x[0];
#pragma unroll
  for (int c = 1; c < PEAK_CHAINS; ++c) r += x[c];
  // One store per work-item keeps the chains alive without adding memory traffic.
  out[get_global_id(0)] = r.s0 + r.s1 + r.s2 + r.s3 + r.s4 + r.s5 + r.s6 + r.s7 + r.s8 + r.s9 +
                          r.sa + r.sb + r.sc + r.sd + r.se + r.sf;
}

// dst = src over n16 float16 elements; each work-item streams a contiguous chunk so CPUs read
// whole cache lines and GPUs still get coalesced access within a chunk.
__kernel void peak_copy(const int n16, const int chunk, __global const float16* src,
                        __global float16* dst) {
  const int begin = get_global_id(0) * chunk;
  const int end = min(begin + chunk, n16);
  for (int i = begin; i < end; ++i) dst[i] = src[i];
}
