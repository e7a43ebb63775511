// GEMM for CPU devices: Y = act(X·Wᵀ + b) (+ R), register-blocked, no local memory.
// @requires gemm_act.cl
//
// W is packed once at load into panels of GEMM_PW = 16·GEMM_NV output columns,
// [ceil(N/GEMM_PW)][K][GEMM_PW] with zero columns past N, so one k step of a panel is GEMM_NV
// contiguous float16 loads and a panel streams linearly through the prefetchers. The register
// tile is GEMM_MR rows × GEMM_PW columns: GEMM_MR·GEMM_NV float16 accumulators, X values
// broadcast straight from memory, explicit fma (12 × 32 by default: 24 accumulators + 2 W
// vectors of the 32 AVX-512 registers). The unrolled loops over the private arrays leave no
// array in memory: LLVM keeps them in registers (checked in PoCL's generated code).
//
// One work-item owns a macro tile of rows_per_item rows × panels_per_item panels and works
// through it row block by row block; per row block it walks K in blocks of k_block, so the
// GEMM_MR × k_block slice of X stays in L1 while the panels' slices stream from L2. Partial
// sums of all but the last K block go through Y. Rows past M are clamped on load (computed,
// never stored) and the last panel of an odd N is stored element-wise: callers pad nothing.

#ifndef GEMM_MR
#define GEMM_MR 12
#endif
#ifndef GEMM_NV
#define GEMM_NV 2
#endif
#define GEMM_PW (16 * GEMM_NV)

#if GEMM_MR * GEMM_NV + GEMM_NV > 30
#error "GEMM_MR·GEMM_NV accumulators and GEMM_NV W vectors must fit 32 vector registers"
#endif

// One finished row segment [n0, n0 + GEMM_PW) of `row`, or its part below N. A partial sum
// (not the last K block) goes out raw; the last adds bias, activation and residual.
void gemm_cpu_store_row(float16* acc, const int row, const int n0, const int N,
                        const int final_block, __global const float* bias, __global float* Y,
                        const int y_off, const int ldy, __global const float* R, const int r_off,
                        const int ldr, const int act) {
  __global float* y = Y + y_off + (size_t)row * ldy + n0;
  const __global float* r = final_block && R ? R + r_off + (size_t)row * ldr + n0 : 0;
  float16 v[GEMM_NV];
#pragma unroll
  for (int j = 0; j < GEMM_NV; ++j)
    v[j] = final_block ? gemm_activate16(acc[j] + vload16(j, bias + n0), act) : acc[j];
  if (n0 + GEMM_PW <= N) {
#pragma unroll
    for (int j = 0; j < GEMM_NV; ++j) {
      if (r) v[j] += vload16(j, r);
      vstore16(v[j], j, y);
    }
    return;
  }
  float t[GEMM_PW];
#pragma unroll
  for (int j = 0; j < GEMM_NV; ++j) vstore16(v[j], j, t);
  for (int j = 0; j < N - n0; ++j) y[j] = r ? t[j] + r[j] : t[j];
}

// The partial sum an earlier K block stored (zeros past N).
void gemm_cpu_load_row(float16* acc, const int row, const int n0, const int N,
                       __global const float* Y, const int y_off, const int ldy) {
  const __global float* y = Y + y_off + (size_t)row * ldy + n0;
  if (n0 + GEMM_PW <= N) {
#pragma unroll
    for (int j = 0; j < GEMM_NV; ++j) acc[j] = vload16(j, y);
    return;
  }
  float t[GEMM_PW];
  for (int j = 0; j < GEMM_PW; ++j) t[j] = j < N - n0 ? y[j] : 0.0f;
#pragma unroll
  for (int j = 0; j < GEMM_NV; ++j) acc[j] = vload16(j, t);
}

// Work-item (i, j): rows [j·rows_per_item, …) × panels [i·panels_per_item, …).
__kernel void gemm_cpu(const int M, const int N, const int K, __global const float* X,
                       const int x_off, const int ldx, __global const float* Wp,
                       __global const float* bias, __global float* Y, const int y_off,
                       const int ldy, __global const float* R, const int r_off, const int ldr,
                       const int act, const int rows_per_item, const int panels_per_item,
                       const int k_block) {
  const int panels = (N + GEMM_PW - 1) / GEMM_PW;
  const int p_begin = get_global_id(0) * panels_per_item;
  const int p_end = min(p_begin + panels_per_item, panels);
  const int m_begin = get_global_id(1) * rows_per_item;
  const int m_end = min(m_begin + rows_per_item, M);
  for (int m0 = m_begin; m0 < m_end; m0 += GEMM_MR) {
    const __global float* x[GEMM_MR];
#pragma unroll
    for (int i = 0; i < GEMM_MR; ++i) x[i] = X + x_off + (size_t)min(m0 + i, M - 1) * ldx;
    for (int k0 = 0; k0 < K; k0 += k_block) {
      const int k1 = min(k0 + k_block, K);
      const int final_block = k1 == K;
      for (int p = p_begin; p < p_end; ++p) {
        const int n0 = p * GEMM_PW;
        float16 acc[GEMM_MR][GEMM_NV];
#pragma unroll
        for (int i = 0; i < GEMM_MR; ++i)
#pragma unroll
          for (int j = 0; j < GEMM_NV; ++j) acc[i][j] = 0.0f;
        if (k0 > 0) {
#pragma unroll
          for (int i = 0; i < GEMM_MR; ++i)
            if (m0 + i < m_end) gemm_cpu_load_row(acc[i], m0 + i, n0, N, Y, y_off, ldy);
        }
        const __global float* w = Wp + ((size_t)p * K + k0) * GEMM_PW;
        for (int k = k0; k < k1; ++k) {
          float16 wv[GEMM_NV];
#pragma unroll
          for (int j = 0; j < GEMM_NV; ++j) wv[j] = vload16(j, w);
          w += GEMM_PW;
#pragma unroll
          for (int i = 0; i < GEMM_MR; ++i) {
            const float16 xb = (float16)(x[i][k]);
#pragma unroll
            for (int j = 0; j < GEMM_NV; ++j) acc[i][j] = fma(xb, wv[j], acc[i][j]);
          }
        }
#pragma unroll
        for (int i = 0; i < GEMM_MR; ++i)
          if (m0 + i < m_end)
            gemm_cpu_store_row(acc[i], m0 + i, n0, N, final_block, bias, Y, y_off, ldy, R,
                               r_off, ldr, act);
      }
    }
  }
}
