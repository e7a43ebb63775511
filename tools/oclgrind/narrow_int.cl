// The minimal reproduction of the noise NaN under Oclgrind (docs/oclgrind.md): the exponent
// step of philox16_neg2log (kernels/philox.cl), on one lane width per kernel. Every line is
// defined by OpenCL C 1.2 (§6.3 e: a true vector relational is -1; §6.12.6 select on vectors
// tests each component's MSB; >> on int is arithmetic; & and - on int16 are plain int math).
// Every input lane is u = 0.0893 = 1.4288 · 2^-4, so e = -4, big = -1 (m > √2), near1 = 0.
#define EXPONENT_STEPS(T, FT, N)                                                      \
  __kernel void steps##N(__global const float* us, __global const uint* ks,            \
                         __global float* out) {                                       \
    const FT u = vload##N(0, us);                                                     \
    const T kk = as_##T(vload##N(0, ks));                                             \
    const T e = ((as_##T(u) >> 23) & 0xff) - 127;                                     \
    const T big = u > 0.05f;                                                          \
    const T near1 = convert_##T(kk >= 0xc00000);                                      \
    vstore##N(convert_##FT(e), 0, out);                        /* expect -4 */        \
    vstore##N(convert_##FT(e - big), 1, out);                  /* expect -3 */        \
    vstore##N(convert_##FT(select(e - big, (T)(0), near1)), 2, out); /* expect -3 */  \
  }
EXPONENT_STEPS(int16, float16, 16)
EXPONENT_STEPS(int8, float8, 8)
EXPONENT_STEPS(int4, float4, 4)
