#pragma once
// Every OpenCL call goes through SIGCL_CL / SIGCL_CL_RET so a failure names the call, the
// error code's symbolic name and where it happened.
#include <CL/cl.h>

#include <string>

#include "host/common/error.h"

namespace sigcl::cl {

// Symbolic name of an OpenCL status code, e.g. "CL_INVALID_WORK_GROUP_SIZE".
const char* error_name(cl_int code);

struct ClError : RuntimeError {
  ClError(cl_int code, const std::string& what) : RuntimeError(what), code(code) {}
  cl_int code;
  // The device refused memory: callers may split work or report it as such.
  bool out_of_memory() const {
    return code == CL_MEM_OBJECT_ALLOCATION_FAILURE || code == CL_OUT_OF_RESOURCES ||
           code == CL_OUT_OF_HOST_MEMORY || code == CL_INVALID_BUFFER_SIZE;
  }
};

// The device's OpenCL C compiler refused a program. what() holds the whole build log (for
// tests and logs); `summary` is one line: the sources, the device and the first error.
struct KernelBuildError : ClError {
  KernelBuildError(cl_int code, const std::string& what, std::string summary, std::string log)
      : ClError(code, what), summary(std::move(summary)), log(std::move(log)) {}
  std::string summary;
  std::string log;
};

// A request that cannot fit the device's memory, found before any device work starts (the
// planner of host/pipeline/device_memory.h): the message says what it needs and what there is.
struct DeviceMemoryError : RuntimeError {
  using RuntimeError::RuntimeError;
};

[[noreturn]] void throw_cl_error(cl_int code, const char* call, const char* file, int line,
                                 const std::string& detail = {});

inline void check(cl_int code, const char* call, const char* file, int line) {
  if (code != CL_SUCCESS) throw_cl_error(code, call, file, line);
}

}  // namespace sigcl::cl

#define SIGCL_CL(call) ::sigcl::cl::check((call), #call, __FILE__, __LINE__)
// For creators that report through an errcode_ret pointer: SIGCL_CL_RET(clCreateX(..., &err)).
#define SIGCL_CL_RET(expr)                                              \
  [&]() {                                                               \
    cl_int sigcl_err_ = CL_SUCCESS;                                     \
    auto sigcl_obj_ = [&](cl_int* err) { return (expr); }(&sigcl_err_); \
    ::sigcl::cl::check(sigcl_err_, #expr, __FILE__, __LINE__);          \
    return sigcl_obj_;                                                  \
  }()
