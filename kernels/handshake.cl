// The Double-Take handshake (docs/sampling.md), in place on x [B, W, C] after a DDIM step: for
// each pair (prev, next) of consecutive windows of one utterance and i < H, w = i / H,
//   blend = (1 − w) · x[prev][W − H + i] + w · x[next][i], written into both.
// pairs [P, 2] holds batch indices, built once per generation. Since W ≥ 2H a window's head and
// tail never overlap, so the pairs touch disjoint elements and run in parallel.
//
// Both overlap regions are contiguous runs of H·C floats, so the launch is (element e of the
// run, pair): contiguous along dimension 0 (a (channel, frame, pair) launch measured 1.4–1.7×
// slower on PoCL). The frame is i = floor((e + ½)/C), computed in fp32 without an integer
// division: (e + ½)/C lies at least ½/C from an integer, far more than the rounding error
// while H·C < 2^22 (the host checks).
__kernel void handshake_blend(const int P, const int W, const int H, const int C,
                              __global const int* pairs, __global float* x) {
  const int e = get_global_id(0), p = get_global_id(1);
  if (e >= H * C || p >= P) return;
  const int i = (int)(((float)e + 0.5f) * (1.0f / (float)C));
  const float w = (float)i / (float)H;
  const size_t a = ((size_t)pairs[2 * p] * W + (W - H)) * C + e;
  const size_t b = (size_t)pairs[2 * p + 1] * W * C + e;
  const float blend = (1.0f - w) * x[a] + w * x[b];
  x[a] = blend;
  x[b] = blend;
}
