// The model works on (x − motion_mean) / motion_std, per feature (docs/design.md#features).
// Launched as (C, rows): the feature index is the work-item's dimension-0 id, so mean/std are
// read contiguously and PoCL vectorises across features (a flat index with i % C measured 3×
// slower: the modulo and the gather of mean[c] defeat the vectoriser).

// y[r, c] = (x[r, c] − mean[c]) / std[c].
__kernel void normalize_features(const int rows, const int C, __global const float* x,
                                 __global const float* mean, __global const float* std_,
                                 __global float* y) {
  const int c = get_global_id(0), r = get_global_id(1);
  if (c >= C || r >= rows) return;
  const size_t i = (size_t)r * C + c;
  y[i] = (x[i] - mean[c]) / std_[c];
}

// x[r, c] = y[r, c] · std[c] + mean[c].
__kernel void denormalize_features(const int rows, const int C, __global const float* y,
                                   __global const float* mean, __global const float* std_,
                                   __global float* x) {
  const int c = get_global_id(0), r = get_global_id(1);
  if (c >= C || r >= rows) return;
  const size_t i = (size_t)r * C + c;
  x[i] = fma(y[i], std_[c], mean[c]);
}
