// @requires philox.cl
// The Gaussian noise of docs/sampling.md: x_T and the per-step z, keyed by (seed, utterance,
// window, element, stream), never by batch position.

// out[b·n + e] = the normal of element e of window b's stream, e < n = W·C. Window b's window
// index and utterance id are read from device buffers [B]. One work-item per 64 elements
// (16 Philox blocks in vector lanes).
__kernel void noise_normal_windows(const int n, const uint stream, const uint2 key,
                                   __global const int* window_index,
                                   __global const int* utterance_id, __global float* out) {
  const int g = get_global_id(0), b = get_global_id(1);
  const int e0 = g * 64;
  if (e0 >= n) return;
  const philox_normals64_t z =
      philox_normals64(g * 16, (uint)window_index[b], (uint)utterance_id[b], stream, key);
  __global float* o = out + (size_t)b * n + e0;
  if (e0 + 64 <= n) {
    for (int k = 0; k < 4; ++k) vstore16(z.v[k], k, o);
  } else {
    for (int i = 0; e0 + i < n; ++i) o[i] = philox_normals64_at(&z, i);
  }
}

// Raw Philox4x32-10 outputs of n counters (4 words each) under one key, through the same
// 16-lane code the noise uses: the device half of the known-answer test.
__kernel void philox_bits(const int n, const uint2 key, __global const uint* counters,
                          __global uint* out) {
  const int g = get_global_id(0);
  if (g * 16 >= n) return;
  uint w[4][16];
  for (int word = 0; word < 4; ++word)
    for (int j = 0; j < 16; ++j) {
      const int i = min(g * 16 + j, n - 1);
      w[word][j] = counters[4 * i + word];
    }
  philox16_t c;
  c.x = vload16(0, w[0]);
  c.y = vload16(0, w[1]);
  c.z = vload16(0, w[2]);
  c.w = vload16(0, w[3]);
  c = philox16_10(c, key);
  vstore16(c.x, 0, w[0]);
  vstore16(c.y, 0, w[1]);
  vstore16(c.z, 0, w[2]);
  vstore16(c.w, 0, w[3]);
  for (int j = 0; j < 16 && g * 16 + j < n; ++j)
    for (int word = 0; word < 4; ++word) out[4 * (g * 16 + j) + word] = w[word][j];
}
