// Block copies between row-major matrices, window by window: strip or insert token rows,
// concatenate column blocks. Launched as (column, frame, window).

// For window b < B, frame n < N, column col < cols:
//   dst[dst_offset + (b·dst_rpw + dst_roff + n)·dst_ld + col] =
//   src[src_offset + (b·src_rpw + src_roff + n)·src_ld + col].
__kernel void copy_window_rows(const int B, const int N, const int cols, __global const float* src,
                               const int src_offset, const int src_ld, const int src_rpw,
                               const int src_roff, __global float* dst, const int dst_offset,
                               const int dst_ld, const int dst_rpw, const int dst_roff) {
  const int col = get_global_id(0), n = get_global_id(1), b = get_global_id(2);
  if (col >= cols || n >= N || b >= B) return;
  const size_t s = (size_t)src_offset + ((size_t)b * src_rpw + src_roff + n) * src_ld + col;
  const size_t d = (size_t)dst_offset + ((size_t)b * dst_rpw + dst_roff + n) * dst_ld + col;
  dst[d] = src[s];
}
