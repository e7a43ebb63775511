// `sigcl devices [--json]`: what OpenCL offers on this machine.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "host/cli/commands.h"
#include "host/runtime/device.h"

namespace sigcl::cli {
namespace {

nlohmann::json to_json(const cl::DeviceInfo& d) {
  return {{"index", d.index},
          {"platform", d.platform_name},
          {"platform_version", d.platform_version},
          {"name", d.name},
          {"vendor", d.vendor},
          {"type", d.type_name()},
          {"simulator", d.is_simulator()},
          {"compute_units", d.compute_units},
          {"clock_mhz", d.clock_mhz},
          {"global_mem_bytes", d.global_mem_bytes},
          {"max_alloc_bytes", d.max_alloc_bytes},
          {"local_mem_bytes", d.local_mem_bytes},
          {"local_mem_emulated", d.local_mem_is_global},
          {"max_work_group_size", d.max_work_group_size},
          {"opencl_c_version", d.opencl_c_version},
          {"driver_version", d.driver_version},
          {"fp16", d.fp16},
          {"fp64", d.fp64}};
}

std::string mib(std::uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

void print_text(const std::vector<cl::DeviceInfo>& devices) {
  // By index: two identical devices share a name, and only one of them is the default.
  const int chosen = cl::select_device(devices, "").index;
  for (const auto& d : devices) {
    std::cout << "[" << d.index << "] " << d.name << (d.index == chosen ? "  (default)" : "")
              << "\n"
              << "    platform      " << d.platform_name << " (" << d.platform_version << ")\n"
              << "    type          " << d.type_name() << ", " << d.compute_units
              << " compute units @ " << d.clock_mhz << " MHz"
              << (d.is_simulator() ? " (a simulator: used only when named)" : "") << "\n"
              << "    memory        global " << mib(d.global_mem_bytes) << " (max alloc "
              << mib(d.max_alloc_bytes) << "), local " << d.local_mem_bytes / 1024 << " KiB"
              << (d.local_mem_is_global ? " (emulated in global memory)" : "") << "\n"
              << "    work-group    max " << d.max_work_group_size << "\n"
              << "    OpenCL C      " << d.opencl_c_version << ", driver " << d.driver_version
              << "\n"
              << "    fp16 " << (d.fp16 ? "yes" : "no") << ", fp64 " << (d.fp64 ? "yes" : "no")
              << "\n";
  }
}

}  // namespace

void add_devices_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("devices", "List OpenCL platforms and devices");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print a JSON array instead of text");
  cmd->callback([json] {
    const auto devices = cl::list_devices();
    if (*json) {
      nlohmann::json arr = nlohmann::json::array();
      for (const auto& d : devices) arr.push_back(to_json(d));
      std::cout << arr.dump(2) << "\n";
    } else {
      print_text(devices);
    }
  });
}

}  // namespace sigcl::cli
