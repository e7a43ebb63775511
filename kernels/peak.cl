// Device peak probes (clpeak style) for the ops harness: fp32 FMA throughput and copy bandwidth.

// Eight independent float16 FMA chains per work-item: enough to cover FMA latency on wide-vector
// CPUs and plenty of parallel work on GPUs. 8 * 16 lanes * 2 flops per iteration.
__kernel void peak_fma(const int iterations, const float a, __global float* out) {
  const float s = (float)get_global_id(0) * 1e-7f;
  float16 b = (float16)(a);
  float16 x0 = (float16)(s), x1 = x0 + 1e-3f, x2 = x0 + 2e-3f, x3 = x0 + 3e-3f;
  float16 x4 = x0 + 4e-3f, x5 = x0 + 5e-3f, x6 = x0 + 6e-3f, x7 = x0 + 7e-3f;
  for (int i = 0; i < iterations; ++i) {
    x0 = fma(x0, b, b); x1 = fma(x1, b, b); x2 = fma(x2, b, b); x3 = fma(x3, b, b);
    x4 = fma(x4, b, b); x5 = fma(x5, b, b); x6 = fma(x6, b, b); x7 = fma(x7, b, b);
  }
  const float16 r = ((x0 + x1) + (x2 + x3)) + ((x4 + x5) + (x6 + x7));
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
