#include "host/cli/commands.h"

namespace sigcl::cli {

CLI::Option* add_device_option(CLI::App& cmd, std::string& spec) {
  return cmd.add_option(
      "--device,-d", spec,
      "OpenCL device: an index from `sigcl devices`, cpu, gpu, or a "
      "case-insensitive part of the device or platform name (default: "
      "$SIGCL_DEVICE, else the first GPU, else the first device); generate also takes a "
      "list (0,1) or all");
}

}  // namespace sigcl::cli
