// Runs tools/oclgrind/narrow_int.cl on the first OpenCL device and prints lane 0 of each step,
// so the same binary can be run plainly (PoCL) and under the `oclgrind` launcher.
// Usage: narrow_int KERNEL.cl [BUILD OPTIONS]
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>
#include <stdio.h>
#include <stdlib.h>

#define CHECK(x)                                                   \
  do {                                                             \
    cl_int st_ = (x);                                              \
    if (st_ != CL_SUCCESS) {                                       \
      fprintf(stderr, "narrow_int: %s failed: %d\n", #x, st_);      \
      exit(1);                                                     \
    }                                                              \
  } while (0)

static char* read_all(const char* path) {
  FILE* f = fopen(path, "rb");
  if (!f) { fprintf(stderr, "narrow_int: cannot open %s\n", path); exit(2); }
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char* s = calloc((size_t)n + 1, 1);
  if (fread(s, 1, (size_t)n, f) != (size_t)n) exit(2);
  fclose(f);
  return s;
}

int main(int argc, char** argv) {
  if (argc < 2) { fprintf(stderr, "usage: narrow_int KERNEL.cl [BUILD OPTIONS]\n"); return 2; }
  const char* options = argc > 2 ? argv[2] : "";
  cl_platform_id platform;
  cl_device_id device;
  cl_int st;
  CHECK(clGetPlatformIDs(1, &platform, NULL));
  CHECK(clGetDeviceIDs(platform, CL_DEVICE_TYPE_ALL, 1, &device, NULL));
  char name[256];
  CHECK(clGetPlatformInfo(platform, CL_PLATFORM_NAME, sizeof name, name, NULL));
  cl_context ctx = clCreateContext(NULL, 1, &device, NULL, NULL, &st);
  CHECK(st);
  cl_command_queue q = clCreateCommandQueue(ctx, device, 0, &st);
  CHECK(st);
  const char* src = read_all(argv[1]);
  cl_program prog = clCreateProgramWithSource(ctx, 1, &src, NULL, &st);
  CHECK(st);
  CHECK(clBuildProgram(prog, 1, &device, options, NULL, NULL));
  float us[16];
  cl_uint ks[16];
  for (int i = 0; i < 16; ++i) us[i] = 0.0893f, ks[i] = 5;
  cl_mem ub = clCreateBuffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof us, us, &st);
  CHECK(st);
  cl_mem kb = clCreateBuffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof ks, ks, &st);
  CHECK(st);
  cl_mem ob = clCreateBuffer(ctx, CL_MEM_WRITE_ONLY, 48 * sizeof(float), NULL, &st);
  CHECK(st);
  const int widths[3] = {16, 8, 4};
  int wrong = 0;
  for (int w = 0; w < 3; ++w) {
    char kname[16];
    snprintf(kname, sizeof kname, "steps%d", widths[w]);
    cl_kernel k = clCreateKernel(prog, kname, &st);
    CHECK(st);
    CHECK(clSetKernelArg(k, 0, sizeof ub, &ub));
    CHECK(clSetKernelArg(k, 1, sizeof kb, &kb));
    CHECK(clSetKernelArg(k, 2, sizeof ob, &ob));
    const size_t one = 1;
    CHECK(clEnqueueNDRangeKernel(q, k, 1, NULL, &one, &one, 0, NULL, NULL));
    float out[48];
    CHECK(clEnqueueReadBuffer(q, ob, CL_TRUE, 0, sizeof out, out, 0, NULL, NULL));
    const float want[3] = {-4, -3, -3};
    printf("%s options='%s' int%-2d e=%g (want -4)  e-big=%g (want -3)  select(e-big,0,near1)=%g"
           " (want -3)\n",
           name, options, widths[w], out[0], out[widths[w]], out[2 * widths[w]]);
    for (int s = 0; s < 3; ++s) wrong += out[s * widths[w]] != want[s];
    clReleaseKernel(k);
  }
  clReleaseMemObject(ub);
  clReleaseMemObject(kb);
  clReleaseMemObject(ob);
  clReleaseProgram(prog);
  clReleaseCommandQueue(q);
  clReleaseContext(ctx);
  free((void*)src);
  return wrong ? 3 : 0;
}
