// The masked JMI blend of docs/sampling.md, in place on x0_hat for all windows at once:
//   x0_hat[f, c] = (1 − Φ) · x0_hat[f, c] + Φ · G_norm[clip frame, c],  Φ = λ · τ[clip frame] · M_j
// for the channels c < 6J of active joints j (c = 6j … 6j+5); every other element is untouched.
//
// The plan (host/ops/jmi.h builds it once per generation):
//   window_segments [B+1]  CSR: window b's segments are [window_segments[b], window_segments[b+1])
//                          in application order (ascending s*, ties as given);
//   segments [S, 8] int32  {ls, le, clip frame of ls, clip row offset, tau offset, mask offset,
//                           λ (float bits), 0}: the window-local frames [ls, le) the segment edits;
//   clips [Σ N_m, 6J]      normalised rot6d; tau [Σ N_m] per clip frame; masks [M, J] 0/1.
// One work-item per (frame, window) applies that frame's segments in order, so overlapping
// segments on the same joints compose exactly as the sequential reference.
#define JMI_SEGMENT_INTS 8

__kernel void jmi_blend_frames(const int B, const int W, const int C, const int J,
                               __global const int* window_segments, __global const int* segments,
                               __global const float* clips, __global const float* tau,
                               __global const float* masks, __global float* x0_hat,
                               const int x0_rpw, const int x0_roff) {
  const int f = get_global_id(0), b = get_global_id(1);
  if (f >= W || b >= B) return;
  const int s_end = window_segments[b + 1];
  __global float* row = x0_hat + ((size_t)b * x0_rpw + x0_roff + f) * C;
  for (int s = window_segments[b]; s < s_end; ++s) {
    __global const int* seg = segments + JMI_SEGMENT_INTS * s;
    const int ls = seg[0], le = seg[1];
    if (f < ls || f >= le) continue;
    const int clip_frame = seg[2] + (f - ls);
    const float phi = as_float(seg[6]) * tau[seg[4] + clip_frame];
    __global const float* g = clips + (size_t)(seg[3] + clip_frame) * (6 * J);
    __global const float* m = masks + seg[5];
    for (int j = 0; j < J; ++j) {
      const float mj = m[j];
      if (mj == 0.0f) continue;  // inactive joints stay bit-identical
      const float pj = phi * mj;
      for (int k = 6 * j; k < 6 * j + 6; ++k) row[k] = (1.0f - pj) * row[k] + pj * g[k];
    }
  }
}
