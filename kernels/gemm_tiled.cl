// GEMM for GPUs: Y = act(X·Wᵀ + b) (+ R) with W as given ([N, K] row-major). One kernel whose
// geometry comes from the host as -D (host/ops/gemm_tiled_config.h owns it; the defaults below
// are its default configuration), in the spirit of CLBlast's xgemm:
//   MWG × NWG   rows × columns of Y per work-group
//   KWG         K step staged per barrier pair
//   MDIMC × NDIMC  work-items along M and N (local size (NDIMC, MDIMC)); each owns
//               MWI × NWI = (MWG/MDIMC) × (NWG/NDIMC) outputs, strided by MDIMC and NDIMC so
//               neighbouring work-items touch neighbouring columns
//   VWK         vector width of the global loads along K (contiguous in X and in W)
//   STAGE       1: X and W tiles go through local memory (two barriers per K step);
//               0: each work-item reads its operands from global memory (caches only)
// Out-of-range rows, columns and K are loaded as zeros and never stored, so any M, N, K works.
// Correct on any device; PoCL runs it slowly (local memory and barriers are emulated there) and
// the tuner picks gemm_cpu.cl there.
// @requires gemm_act.cl

#ifndef MWG
#define MWG 64
#endif
#ifndef NWG
#define NWG 64
#endif
#ifndef KWG
#define KWG 16
#endif
#ifndef MDIMC
#define MDIMC 16
#endif
#ifndef NDIMC
#define NDIMC 16
#endif
#ifndef VWK
#define VWK 1
#endif
#ifndef STAGE
#define STAGE 1
#endif
#define MWI (MWG / MDIMC)
#define NWI (NWG / NDIMC)
#define GEMM_THREADS (MDIMC * NDIMC)

#if MWG % MDIMC || NWG % NDIMC || KWG % VWK || (VWK != 1 && VWK != 2 && VWK != 4)
#error "MWG, NWG must be multiples of MDIMC, NDIMC; KWG of VWK; VWK one of 1, 2, 4"
#endif

#if STAGE
// dst[kk][row] (row stride tile + 1: the staging stores go down a column, the padding spreads
// them over banks) = A[row0 + row][k0 + kk], zero past `rows` or K. Every work-item of the
// group calls it; together they write every dst[kk][row], kk < KWG, row < tile.
inline void gemm_stage(__local float* dst, const int tile, __global const float* A,
                       const int a_off, const int lda, const int rows, const int row0,
                       const int k0, const int K, const int flat) {
  for (int e = flat; e < tile * (KWG / VWK); e += GEMM_THREADS) {
    // kk from e − row·(KWG/VWK), not e % (KWG/VWK): see attention_group.cl on `freeze`.
    const int row = e / (KWG / VWK), kk = (e - row * (KWG / VWK)) * VWK, k = k0 + kk;
    const int r = row0 + row;
    float v[VWK];
    if (r < rows && k + VWK <= K) {
      __global const float* p = A + a_off + (size_t)r * lda + k;
#if VWK == 4
      const float4 t = vload4(0, p);
      v[0] = t.x, v[1] = t.y, v[2] = t.z, v[3] = t.w;
#elif VWK == 2
      const float2 t = vload2(0, p);
      v[0] = t.x, v[1] = t.y;
#else
      v[0] = p[0];
#endif
    } else {
      for (int u = 0; u < VWK; ++u)
        v[u] = r < rows && k + u < K ? A[a_off + (size_t)r * lda + k + u] : 0.0f;
    }
    for (int u = 0; u < VWK; ++u) dst[(kk + u) * (tile + 1) + row] = v[u];
  }
}
#endif

__kernel __attribute__((reqd_work_group_size(NDIMC, MDIMC, 1))) void gemm_tiled(
    const int M, const int N, const int K, __global const float* X, const int x_off,
    const int ldx, __global const float* W, __global const float* bias, __global float* Y,
    const int y_off, const int ldy, __global const float* R, const int r_off, const int ldr,
    const int act) {
  const int lx = get_local_id(0), ly = get_local_id(1);
  const int n_tile = get_group_id(0) * NWG, m_tile = get_group_id(1) * MWG;

  float acc[MWI][NWI];
  for (int i = 0; i < MWI; ++i)
    for (int j = 0; j < NWI; ++j) acc[i][j] = 0.0f;

#if STAGE
  __local float xs[KWG * (MWG + 1)];
  __local float ws[KWG * (NWG + 1)];
  const int flat = ly * NDIMC + lx;
  // K is uniform over the group, so every work-item runs the same number of steps and reaches
  // every barrier.
  for (int k0 = 0; k0 < K; k0 += KWG) {
    gemm_stage(xs, MWG, X, x_off, ldx, M, m_tile, k0, K, flat);
    gemm_stage(ws, NWG, W, 0, K, N, n_tile, k0, K, flat);
    barrier(CLK_LOCAL_MEM_FENCE);
    for (int kk = 0; kk < KWG; ++kk) {
      float a[MWI], b[NWI];
      for (int i = 0; i < MWI; ++i) a[i] = xs[kk * (MWG + 1) + ly + i * MDIMC];
      for (int j = 0; j < NWI; ++j) b[j] = ws[kk * (NWG + 1) + lx + j * NDIMC];
      for (int i = 0; i < MWI; ++i)
        for (int j = 0; j < NWI; ++j) acc[i][j] = fma(a[i], b[j], acc[i][j]);
    }
    barrier(CLK_LOCAL_MEM_FENCE);
  }
#else
  // Rows and columns past M and N are clamped on load (computed, never stored).
  __global const float* xr[MWI];
  __global const float* wr[NWI];
  for (int i = 0; i < MWI; ++i)
    xr[i] = X + x_off + (size_t)min(m_tile + ly + i * MDIMC, M - 1) * ldx;
  for (int j = 0; j < NWI; ++j) wr[j] = W + (size_t)min(n_tile + lx + j * NDIMC, N - 1) * K;
  for (int k = 0; k < K; ++k) {
    float a[MWI], b[NWI];
    for (int i = 0; i < MWI; ++i) a[i] = xr[i][k];
    for (int j = 0; j < NWI; ++j) b[j] = wr[j][k];
    for (int i = 0; i < MWI; ++i)
      for (int j = 0; j < NWI; ++j) acc[i][j] = fma(a[i], b[j], acc[i][j]);
  }
#endif

  for (int i = 0; i < MWI; ++i) {
    const int m = m_tile + ly + i * MDIMC;
    if (m >= M) continue;
    for (int j = 0; j < NWI; ++j) {
      const int n = n_tile + lx + j * NDIMC;
      if (n >= N) continue;
      float v = gemm_activate(acc[i][j] + bias[n], act);
      if (R) v += R[r_off + (size_t)m * ldr + n];
      Y[y_off + (size_t)m * ldy + n] = v;
    }
  }
}
