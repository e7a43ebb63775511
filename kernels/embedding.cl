// Row gathers: the word embedding (text_emb) and pe[timestep]. Launched as (column, row).

// out[out_offset + i·out_ld + col] = table[ids[ids_offset + i], col] for i < n, col < D; an id
// outside [0, V) gives a zero row (the host validates ids earlier, this only keeps reads in
// bounds). out_ld ≥ D lets the rows land in a column slice of a wider matrix.
__kernel void gather_rows(const int n, const int D, const int V, __global const float* table,
                          __global const int* ids, const int ids_offset, __global float* out,
                          const int out_offset, const int out_ld) {
  const int col = get_global_id(0), i = get_global_id(1);
  if (col >= D || i >= n) return;
  const int id = ids[ids_offset + i];
  out[out_offset + (size_t)i * out_ld + col] =
      (id >= 0 && id < V) ? table[(size_t)id * D + col] : 0.0f;
}
