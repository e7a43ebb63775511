// The epilogue of the CLBlast candidate: CLBlast leaves X·Wᵀ in Y; this adds bias, activation
// and residual in place, Y = act(Y + b) (+ R). One work-item per element, columns fastest.
// @requires gemm_act.cl

__kernel void gemm_epilogue(const int M, const int N, __global const float* bias,
                            __global float* Y, const int y_off, const int ldy,
                            __global const float* R, const int r_off, const int ldr,
                            const int act) {
  const int n = get_global_id(0), m = get_global_id(1);
  if (n >= N || m >= M) return;
  __global float* y = Y + y_off + (size_t)m * ldy + n;
  float v = gemm_activate(*y + bias[n], act);
  if (R) v += R[r_off + (size_t)m * ldr + n];
  *y = v;
}
