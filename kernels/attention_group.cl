// Fused multi-head self-attention for GPUs, flash-attention style: the same contract as
// attention.cl (softmax(Q·Kᵀ/√hd)·V per (window, head), read from the QKV projection's rows
// [Q | K | V], written ready for the out-projection), shaped for work-groups.
//
// A work-group of ATT_BQ work-items takes ATT_BQ queries of one (window, head): work-item i
// owns query q0 + i, its scaled q and its output row in registers. The group walks the keys in
// tiles of ATT_BK: all its work-items stage the tile's K and V rows (ATT_BK × ATT_HD each) in
// local memory, then each work-item scores its query against the tile (every work-item reads
// the same local address at once: a broadcast), updates its running max m and sum l once per
// tile (online softmax, exp2 of log2-scaled scores) and accumulates P·V. ATT_HD, ATT_BQ and
// ATT_BK come from host/ops/attention.cpp as -D.
//
// Barrier discipline: queries past L are clamped on load and never stored, so every work-item
// runs every tile and reaches both barriers; key rows past L are staged clamped (the tiles are
// fully written) and their scores masked to −∞.

#ifndef ATT_HD
#define ATT_HD 64  // head dim, exact
#endif
#ifndef ATT_BQ
#define ATT_BQ 64  // queries (work-items) per work-group
#endif
#ifndef ATT_BK
#define ATT_BK 32  // keys per local tile
#endif

__kernel __attribute__((reqd_work_group_size(ATT_BQ, 1, 1))) void attention_group(
    const int L, const int heads, const float q_scale, __global const float* qkv,
    const int qkv_off, const int ld_qkv, __global float* out, const int out_off,
    const int ld_out) {
  __local float ks[ATT_BK * ATT_HD];
  __local float vs[ATT_BK * ATT_HD];
  const int lid = get_local_id(0);
  const int qi = get_group_id(0) * ATT_BQ + lid;
  const int h = get_group_id(1), b = get_group_id(2);
  const int D = heads * ATT_HD;
  __global const float* base = qkv + qkv_off + (size_t)b * L * ld_qkv + h * ATT_HD;

  float q[ATT_HD], o[ATT_HD];
  __global const float* qrow = base + (size_t)min(qi, L - 1) * ld_qkv;
  for (int d = 0; d < ATT_HD; ++d) {
    q[d] = qrow[d] * q_scale;
    o[d] = 0.0f;
  }
  float m = -INFINITY, l = 0.0f;

  for (int k0 = 0; k0 < L; k0 += ATT_BK) {
    const int n = min(ATT_BK, L - k0);
    // Consecutive work-items read consecutive dims of one key row (coalesced). d is written
    // as e − j·ATT_HD, not e % ATT_HD: LLVM turns a div/rem pair into `freeze`, which Debian's
    // Oclgrind 21.10 cannot check for uninitialized values.
    for (int e = lid; e < ATT_BK * ATT_HD; e += ATT_BQ) {
      const int j = e / ATT_HD, d = e - j * ATT_HD;
      __global const float* kr = base + (size_t)min(k0 + j, L - 1) * ld_qkv + D;
      ks[e] = kr[d];
      vs[e] = kr[D + d];
    }
    barrier(CLK_LOCAL_MEM_FENCE);
    float s[ATT_BK];
    float m_tile = m;
    for (int j = 0; j < ATT_BK; ++j) {
      float acc = 0.0f;
      for (int d = 0; d < ATT_HD; ++d) acc = fma(q[d], ks[j * ATT_HD + d], acc);
      s[j] = j < n ? acc : -INFINITY;
      m_tile = fmax(m_tile, s[j]);
    }
    // n ≥ 1, so m_tile is finite; the first tile's alpha is exp2(−∞) = 0.
    const float alpha = exp2(m - m_tile);
    l *= alpha;
    for (int d = 0; d < ATT_HD; ++d) o[d] *= alpha;
    for (int j = 0; j < ATT_BK; ++j) {
      const float p = exp2(s[j] - m_tile);
      l += p;
      for (int d = 0; d < ATT_HD; ++d) o[d] = fma(p, vs[j * ATT_HD + d], o[d]);
    }
    m = m_tile;
    barrier(CLK_LOCAL_MEM_FENCE);  // the tile is read by all before the next one is staged
  }

  if (qi < L) {
    const float inv = 1.0f / l;
    __global float* orow = out + out_off + ((size_t)b * L + qi) * ld_out + h * ATT_HD;
    for (int d = 0; d < ATT_HD; ++d) orow[d] = o[d] * inv;
  }
}
