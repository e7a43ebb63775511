// The model works on (x − motion_mean) / motion_std, per feature (DESIGN §1).

// y[r, c] = (x[r, c] − mean[c]) / std[c] over rows × C elements.
__kernel void normalize_features(const int n, const int C, __global const float* x,
                                 __global const float* mean, __global const float* std_,
                                 __global float* y) {
  const int i = get_global_id(0);
  if (i >= n) return;
  const int c = i % C;
  y[i] = (x[i] - mean[c]) / std_[c];
}

// x[r, c] = y[r, c] · std[c] + mean[c].
__kernel void denormalize_features(const int n, const int C, __global const float* y,
                                   __global const float* mean, __global const float* std_,
                                   __global float* x) {
  const int i = get_global_id(0);
  if (i >= n) return;
  const int c = i % C;
  x[i] = fma(y[i], std_[c], mean[c]);
}
