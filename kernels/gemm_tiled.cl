// GEMM for GPUs: Y = act(X·Wᵀ + b) (+ R) with W as given ([N, K] row-major), tiled through
// local memory. A 16 × 16 work-group computes a 64 × 64 tile of Y, 4 × 4 outputs per work-item
// strided by 16 so that neighbouring work-items touch neighbouring columns. Per step it stages a
// 64 × 16 slice of X and of W in local memory (the loads run along K, contiguous in both), then
// each work-item accumulates its 16 outputs from registers. Out-of-range rows, columns and K are
// loaded as zeros and never stored, so any M, N, K works. Correct on any device; PoCL runs it
// slowly (local memory and barriers are emulated there) and uses gemm_cpu.cl instead.
// @requires gemm_act.cl

#define TILED_T 64   // tile edge in Y
#define TILED_K 16   // K step staged per barrier pair
#define TILED_L 16   // work-group edge
#define TILED_R (TILED_T / TILED_L)  // outputs per work-item and dimension

__kernel __attribute__((reqd_work_group_size(TILED_L, TILED_L, 1))) void gemm_tiled(
    const int M, const int N, const int K, __global const float* X, const int x_off,
    const int ldx, __global const float* W, __global const float* bias, __global float* Y,
    const int y_off, const int ldy, __global const float* R, const int r_off, const int ldr,
    const int act) {
  // +1 column: the staging stores go down a column, the padding spreads them over banks.
  __local float xs[TILED_K][TILED_T + 1];
  __local float ws[TILED_K][TILED_T + 1];
  const int lx = get_local_id(0), ly = get_local_id(1);
  const int flat = ly * TILED_L + lx;
  const int n_tile = get_group_id(0) * TILED_T, m_tile = get_group_id(1) * TILED_T;

  float acc[TILED_R][TILED_R];
  for (int i = 0; i < TILED_R; ++i)
    for (int j = 0; j < TILED_R; ++j) acc[i][j] = 0.0f;

  for (int k0 = 0; k0 < K; k0 += TILED_K) {
    // 64 rows × 16 k per operand, 4 elements per work-item; consecutive work-items read
    // consecutive k of one row.
    for (int e = flat; e < TILED_T * TILED_K; e += TILED_L * TILED_L) {
      const int row = e / TILED_K, kk = e % TILED_K, k = k0 + kk;
      const int m = m_tile + row, n = n_tile + row;
      xs[kk][row] = m < M && k < K ? X[x_off + (size_t)m * ldx + k] : 0.0f;
      ws[kk][row] = n < N && k < K ? W[(size_t)n * K + k] : 0.0f;
    }
    barrier(CLK_LOCAL_MEM_FENCE);
    for (int kk = 0; kk < TILED_K; ++kk) {
      float a[TILED_R], b[TILED_R];
      for (int i = 0; i < TILED_R; ++i) a[i] = xs[kk][ly + i * TILED_L];
      for (int j = 0; j < TILED_R; ++j) b[j] = ws[kk][lx + j * TILED_L];
      for (int i = 0; i < TILED_R; ++i)
        for (int j = 0; j < TILED_R; ++j) acc[i][j] = fma(a[i], b[j], acc[i][j]);
    }
    barrier(CLK_LOCAL_MEM_FENCE);
  }

  for (int i = 0; i < TILED_R; ++i) {
    const int m = m_tile + ly + i * TILED_L;
    if (m >= M) continue;
    for (int j = 0; j < TILED_R; ++j) {
      const int n = n_tile + lx + j * TILED_L;
      if (n >= N) continue;
      float v = gemm_activate(acc[i][j] + bias[n], act);
      if (R) v += R[r_off + (size_t)m * ldr + n];
      Y[y_off + (size_t)m * ldy + n] = v;
    }
  }
}
