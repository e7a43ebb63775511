#pragma once
// How the CLI reports a failure: one line on stderr and an exit code that tells its kind apart
// (docs/decisions.md "Exit codes").
#include <exception>
#include <string>

#include "host/common/error.h"

namespace sigcl::cl {

constexpr int kExitRuntime = 1;  // an OpenCL call, I/O, anything else the machine refused
constexpr int kExitInput = 2;    // bad input: a flag, a file, a device name
constexpr int kExitOutOfMemory =
    3;  // the device (or host) refused memory, or the request cannot fit it
constexpr int kExitKernelBuild = 4;  // the device's OpenCL compiler refused a kernel
constexpr int kExitNonFinite = 5;    // the device produced non-finite motion: nothing written

// The final sample of a request held NaN or ±inf (host/pipeline/sample_check.h).
struct NonFiniteSampleError : RuntimeError {
  using RuntimeError::RuntimeError;
};

struct Failure {
  int exit_code = kExitRuntime;
  std::string line;  // without the "sigcl: " prefix, no newline
};

// The exit code and message line for `e`. A kernel build failure writes its full build log to a
// file (`log_dir`, default $TMPDIR or /tmp) and names that file in the line.
Failure describe_failure(const std::exception& e, const std::string& log_dir = {});

}  // namespace sigcl::cl
