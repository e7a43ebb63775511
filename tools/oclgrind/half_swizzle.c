// Runs both kernels of half_swizzle.cl once on the first OpenCL device and prints out[0] of
// each. Usage: half_swizzle KERNEL.cl [BUILD OPTIONS]; run it under `oclgrind --uninitialized`.
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  FILE* f = fopen(argv[1], "rb");
  if (!f) return 2;
  static char src[65536];
  const size_t n = fread(src, 1, sizeof src - 1, f);
  fclose(f);
  src[n] = 0;
  const char* s = src;
  cl_platform_id p;
  cl_device_id d;
  cl_int st;
  if (clGetPlatformIDs(1, &p, NULL) || clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, 1, &d, NULL)) return 1;
  cl_context c = clCreateContext(NULL, 1, &d, NULL, NULL, &st);
  cl_command_queue q = clCreateCommandQueue(c, d, 0, &st);
  cl_program pr = clCreateProgramWithSource(c, 1, &s, NULL, &st);
  if (clBuildProgram(pr, 1, &d, argc > 2 ? argv[2] : "", NULL, NULL)) return 1;
  float in[16], out[16];
  for (int i = 0; i < 16; ++i) in[i] = (float)i;
  cl_mem a = clCreateBuffer(c, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof in, in, &st);
  cl_mem b = clCreateBuffer(c, CL_MEM_WRITE_ONLY, sizeof out, NULL, &st);
  const char* names[2] = {"k_halves", "k_components"};
  for (int i = 0; i < 2; ++i) {
    cl_kernel k = clCreateKernel(pr, names[i], &st);
    clSetKernelArg(k, 0, sizeof a, &a);
    clSetKernelArg(k, 1, sizeof b, &b);
    const size_t one = 1;
    clEnqueueNDRangeKernel(q, k, 1, NULL, &one, &one, 0, NULL, NULL);
    clEnqueueReadBuffer(q, b, CL_TRUE, 0, sizeof out, out, 0, NULL, NULL);
    printf("%s out[0]=%g (want 56.25)\n", names[i], out[0]);
    clReleaseKernel(k);
  }
  clReleaseMemObject(a);
  clReleaseMemObject(b);
  clReleaseProgram(pr);
  clReleaseCommandQueue(q);
  clReleaseContext(c);
  return 0;
}
