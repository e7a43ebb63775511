// The Double-Take handshake (docs/sampling.md), in place on x [B, W, C] after a DDIM step: for
// each pair (prev, next) of consecutive windows of one utterance and i < H, w = i / H,
//   blend = (1 − w) · x[prev][W − H + i] + w · x[next][i], written into both.
// pairs [P, 2] holds batch indices, built once per generation. Since W ≥ 2H a window's head and
// tail never overlap, so the pairs touch disjoint elements and run in parallel.
// Launched as (channel, i, pair).
__kernel void handshake_blend(const int P, const int W, const int H, const int C,
                              __global const int* pairs, __global float* x) {
  const int c = get_global_id(0), i = get_global_id(1), p = get_global_id(2);
  if (c >= C || i >= H || p >= P) return;
  const float w = (float)i / (float)H;
  const size_t a = ((size_t)pairs[2 * p] * W + (W - H + i)) * C + c;
  const size_t b = ((size_t)pairs[2 * p + 1] * W + i) * C + c;
  const float blend = (1.0f - w) * x[a] + w * x[b];
  x[a] = blend;
  x[b] = blend;
}
