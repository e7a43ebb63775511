// y = a * x + y over n elements: the smallest kernel whose result proves a device computes.
__kernel void selftest_axpy(const int n, const float a, __global const float* x,
                            __global float* y) {
  const int i = get_global_id(0);
  if (i < n) y[i] = fma(a, x[i], y[i]);
}
