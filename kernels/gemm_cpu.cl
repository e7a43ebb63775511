// GEMM for CPU devices: Y = act(X·Wᵀ + b) (+ R), register-blocked, no local memory.
// @requires gemm_act.cl
//
// W is packed once at load into panels of GEMM_PW = 16·GEMM_NV output columns,
// [ceil(N/GEMM_PW)][K][GEMM_PW] with zero columns past N, so one k step of a panel is GEMM_NV
// contiguous float16 loads and a panel streams linearly through the prefetchers. The register
// tile is GEMM_MR rows × GEMM_PW columns: GEMM_MR·GEMM_NV float16 accumulators, X values
// broadcast straight from memory, explicit fma. The default 6 × 64 (24 accumulators, 4 W
// vectors, 6 broadcasts per k step) measured ~10 % faster end to end than 12 × 32 (24
// accumulators but 12 broadcasts for 2 W vectors) and than 8 × 48 or 4 × 96; the k loop is
// unrolled by GEMM_KU. The unrolled loops over the private arrays leave no array in memory:
// LLVM keeps them in registers (checked in PoCL's generated code).
//
// One work-item owns rows_per_item rows × panels_per_item panels (the host gives it every row
// and one or two panels): the item's panels (K·256 bytes each, 128 KB at K = 512) stay in L2
// while all its row blocks pass, each accumulating its full K in registers, and the row block's
// slice of X (GEMM_MR·K floats) stays in L1 across the panels. So each panel comes from memory
// once per launch: the earlier split into 96-row × 8-panel items streamed every panel from
// memory once per row group, and with the weights cold (a model's layers do not fit in L2) that
// ran the layers ~1.5× slower than a warm-cache benchmark of the same shapes. (Blocking K to
// keep a panel slice in L1, with partial sums through Y, measured slower.) Rows past M are
// clamped on load (computed, never stored) and the last panel of an odd N is stored
// element-wise: callers pad nothing.

#ifndef GEMM_MR
#define GEMM_MR 6
#endif
#ifndef GEMM_NV
#define GEMM_NV 4
#endif
#ifndef GEMM_KU
#define GEMM_KU 4
#endif
#define GEMM_PW (16 * GEMM_NV)

#if GEMM_MR * GEMM_NV + GEMM_NV > 30
#error "GEMM_MR·GEMM_NV accumulators and GEMM_NV W vectors must fit 32 vector registers"
#endif

// One finished row segment [n0, n0 + GEMM_PW) of `row`, or its part below N: bias, activation
// and residual added.
void gemm_cpu_store_row(float16* acc, const int row, const int n0, const int N,
                        __global const float* bias, __global float* Y, const int y_off,
                        const int ldy, __global const float* R, const int r_off, const int ldr,
                        const int act) {
  __global float* y = Y + y_off + (size_t)row * ldy + n0;
  const __global float* r = R ? R + r_off + (size_t)row * ldr + n0 : 0;
  float16 v[GEMM_NV];
#pragma unroll
  for (int j = 0; j < GEMM_NV; ++j) v[j] = gemm_activate16(acc[j] + vload16(j, bias + n0), act);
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

// Work-item (i, j): panels [i·panels_per_item, …) × rows [j·rows_per_item, …), row block by row
// block, each against every panel of the item.
__kernel void gemm_cpu(const int M, const int N, const int K, __global const float* X,
                       const int x_off, const int ldx, __global const float* Wp,
                       __global const float* bias, __global float* Y, const int y_off,
                       const int ldy, __global const float* R, const int r_off, const int ldr,
                       const int act, const int rows_per_item, const int panels_per_item) {
  const int panels = (N + GEMM_PW - 1) / GEMM_PW;
  const int p_begin = get_global_id(0) * panels_per_item;
  const int p_end = min(p_begin + panels_per_item, panels);
  const int m_begin = get_global_id(1) * rows_per_item;
  const int m_end = min(m_begin + rows_per_item, M);
  for (int m0 = m_begin; m0 < m_end; m0 += GEMM_MR) {
    const __global float* x = X + x_off + (size_t)m0 * ldx;
    int row_off[GEMM_MR];  // rows past M read the last row again (computed, never stored)
#pragma unroll
    for (int i = 0; i < GEMM_MR; ++i) row_off[i] = (min(m0 + i, M - 1) - m0) * ldx;
    for (int p = p_begin; p < p_end; ++p) {
      const int n0 = p * GEMM_PW;
      const __global float* w_panel = Wp + (size_t)p * K * GEMM_PW;
      float16 acc[GEMM_MR][GEMM_NV];
#pragma unroll
      for (int i = 0; i < GEMM_MR; ++i)
#pragma unroll
        for (int j = 0; j < GEMM_NV; ++j) acc[i][j] = 0.0f;
      const __global float* w = w_panel;
#pragma unroll GEMM_KU
      for (int k = 0; k < K; ++k) {
        float16 wv[GEMM_NV];
#pragma unroll
        for (int j = 0; j < GEMM_NV; ++j) wv[j] = vload16(j, w);
        w += GEMM_PW;
#pragma unroll
        for (int i = 0; i < GEMM_MR; ++i) {
          const float16 xb = (float16)(x[row_off[i] + k]);
#pragma unroll
          for (int j = 0; j < GEMM_NV; ++j) acc[i][j] = fma(xb, wv[j], acc[i][j]);
        }
      }
#pragma unroll
      for (int i = 0; i < GEMM_MR; ++i)
        if (m0 + i < m_end)
          gemm_cpu_store_row(acc[i], m0 + i, n0, N, bias, Y, y_off, ldy, R, r_off, ldr, act);
    }
  }
}
