// `sigcl`: the command-line front end. Exit codes: 0 success, 1 runtime failure (device, I/O),
// 2 bad input (a flag, a file, a device name), 3 out of memory (the device refused an
// allocation, or the request cannot fit it), 4 a kernel the device's compiler refused,
// 5 the device produced non-finite motion (nothing written).
#include <iostream>

#include "host/cli/commands.h"
#include "host/common/error.h"
#include "host/runtime/cl_check.h"
#include "host/runtime/failure.h"

int main(int argc, char** argv) {
  CLI::App app{
      "sigcl: SiGnature co-speech gesture diffusion with Joint Motion Integration, on any "
      "OpenCL device"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "sigcl 0.1.0");
  sigcl::cli::add_devices_command(app);
  sigcl::cli::add_selftest_command(app);
  sigcl::cli::add_ops_command(app);
  sigcl::cli::add_inspect_command(app);
  sigcl::cli::add_gesture_mask_command(app);
  sigcl::cli::add_forward_command(app);
  sigcl::cli::add_generate_command(app);
  sigcl::cli::add_bench_command(app);
  sigcl::cli::add_render_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    const sigcl::cl::Failure f = sigcl::cl::describe_failure(e);
    std::cerr << "sigcl: " << f.line << "\n";
    return f.exit_code;
  }
  return 0;
}
