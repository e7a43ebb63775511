#pragma once
// The error kinds sigcl distinguishes, and the process exit code each maps to.
#include <stdexcept>
#include <string>

namespace sigcl {

// Something the user asked for or handed us is wrong (a file, a flag, a device name).
// The CLI exits with 2 and prints the message as one line.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The machine refused: an OpenCL call failed, the device ran out of memory, a build failed.
// The CLI exits with 1 (3 when the device refused memory, see ClError).
struct RuntimeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace sigcl
