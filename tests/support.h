#pragma once
// Shared by the test files: the device under test and a way to run the sigcl binary.
#include <string>

#include "host/runtime/context.h"

namespace sigcl::test {

// The device named by SIGCL_DEVICE, else the default rule's. Created once per process. With no
// OpenCL device this throws, so every test that needs one fails: tests never skip silently.
cl::Context& context();

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs the built `sigcl` with `args` (a shell-quoted string) and optional `env` assignments
// ("A=1 B=2") placed before it.
CliResult run_cli(const std::string& args, const std::string& env = {});
// Runs a shell command line (stdout and stderr together), e.g. a script of the repository.
CliResult run_command(const std::string& command);

// A fresh empty folder under the system temp dir, removed at process exit.
std::string temp_dir();

}  // namespace sigcl::test
