// `sigcl selftest [--device D]`: builds every embedded kernel on the device and checks one.
#include <iostream>

#include "host/cli/commands.h"
#include "host/common/error.h"
#include "host/runtime/context.h"
#include "host/runtime/selftest.h"

namespace sigcl::cli {

void add_selftest_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("selftest", "Build every kernel on a device and check a result");
  auto spec = std::make_shared<std::string>();
  add_device_option(*cmd, *spec);
  cmd->callback([spec] {
    const cl::DeviceInfo dev = cl::select_device(*spec);
    std::cout << "device: [" << dev.index << "] " << dev.name << " (" << dev.platform_name << ", "
              << dev.type_name() << ")\n";
    cl::Context ctx(dev);
    const auto r = cl::run_selftest(
        ctx, [](const std::string& name) { std::cout << "  built " << name << "\n"; });
    std::cout << "kernels built: " << r.sources_built << "\n"
              << "check kernel max |error|: " << r.max_abs_error << "\n"
              << (r.passed ? "selftest passed" : "selftest FAILED") << "\n";
    if (!r.passed) throw RuntimeError("selftest failed on " + dev.name);
  });
}

}  // namespace sigcl::cli
