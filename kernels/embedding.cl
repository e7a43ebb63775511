// @requires vec16.cl
// Row gathers: the word embedding (text_emb) and pe[timestep]. Each work-item copies 16
// columns of one row with explicit float16 (see vec16.cl: the row base depends on a loaded id).

// out[out_offset + i·out_ld + col] = table[ids[ids_offset + i], col] for i < n, col < D; an id
// outside [0, V) gives a zero row (the host validates ids earlier, this only keeps reads in
// bounds). out_ld ≥ D lets the rows land in a column slice of a wider matrix.
__kernel void gather_rows(const int n, const int D, const int V, __global const float* table,
                          __global const int* ids, const int ids_offset, __global float* out,
                          const int out_offset, const int out_ld) {
  const int col = get_global_id(0) * 16, i = get_global_id(1);
  if (col >= D || i >= n) return;
  const int id = ids[ids_offset + i];
  const int count = D - col;
  const float16 v =
      (id >= 0 && id < V) ? vec16_load(table + (size_t)id * D + col, count) : (float16)(0.0f);
  vec16_store(v, out + out_offset + (size_t)i * out_ld + col, count);
}
