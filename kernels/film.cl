// Assembly of the transformer input seq [B, N+1, D] (DESIGN §2 steps 5–8): the frame rows
// (FiLM-modulated motion embedding next to the local condition) and the token row, each with
// its sinusoidal position added, written straight into seq so no concat buffer exists.
// Launched as (column, row) so each row is read and written contiguously.

// Rows 1..N of each window: seq[b, 1+n, :] = [h ⊙ (1 + gamma) + beta | c] + pe[1+n, :], where
// row r = b·N + n of gamma_beta [B·N, 2·dm] holds gamma then beta (torch chunk(2, -1)).
__kernel void film_concat_rows(const int rows, const int N, const int dm, const int dc,
                               __global const float* h, __global const float* gamma_beta,
                               __global const float* c, __global const float* pe,
                               __global float* seq) {
  const int col = get_global_id(0), r = get_global_id(1);
  const int D = dm + dc;
  if (col >= D || r >= rows) return;
  const int b = r / N, n = r - b * N;
  const float p = pe[(size_t)(1 + n) * D + col];
  float v;
  if (col < dm) {
    __global const float* gb = gamma_beta + (size_t)r * 2 * dm;
    v = fma(h[(size_t)r * dm + col], 1.0f + gb[col], gb[dm + col]);
  } else {
    v = c[(size_t)r * dc + (col - dm)];
  }
  seq[((size_t)b * (N + 1) + 1 + n) * D + col] = v + p;
}

// Row 0 of each window: seq[b, 0, :] = temb[b · temb_stride] + gproj[b] + pe[0], where
// temb_stride is 1 (a timestep embedding per window) or 0 (one shared by all windows).
__kernel void token_rows(const int B, const int N, const int D, __global const float* temb,
                         const int temb_row, const int temb_stride, __global const float* gproj,
                         __global const float* pe, __global float* seq) {
  const int col = get_global_id(0), b = get_global_id(1);
  if (col >= D || b >= B) return;
  const float e = temb[((size_t)temb_row + (size_t)b * temb_stride) * D + col] + gproj[(size_t)b * D + col];
  seq[(size_t)b * (N + 1) * D + col] = e + pe[col];
}
