#include "host/runtime/failure.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>

#include "host/common/error.h"
#include "host/common/message.h"
#include "host/runtime/cl_check.h"

namespace sigcl::cl {
namespace {

// Lines of a multi-line message joined with "; ", then made safe for one line.
std::string flatten(const std::string& text) {
  std::string joined;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    std::string line = text.substr(at, end - at);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) joined += (joined.empty() ? "" : "; ") + line;
    at = end + 1;
  }
  return one_line(joined);
}

std::string save_build_log(const std::string& log, const std::string& log_dir) {
  std::string dir = log_dir;
  if (dir.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    dir = tmp && *tmp ? tmp : "/tmp";
  }
  const std::string path =
      (std::filesystem::path(dir) / ("sigcl-build-" + std::to_string(::getpid()) + ".log"))
          .string();
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << log;
  f.close();
  return f ? path : std::string();
}

}  // namespace

Failure describe_failure(const std::exception& e, const std::string& log_dir) {
  if (dynamic_cast<const InputError*>(&e)) return {kExitInput, flatten(e.what())};
  if (dynamic_cast<const NonFiniteSampleError*>(&e)) return {kExitNonFinite, flatten(e.what())};
  if (dynamic_cast<const DeviceMemoryError*>(&e)) return {kExitOutOfMemory, flatten(e.what())};
  if (dynamic_cast<const std::bad_alloc*>(&e))
    return {kExitOutOfMemory, "out of host memory (" + std::string(e.what()) + ")"};
  if (const auto* build = dynamic_cast<const KernelBuildError*>(&e)) {
    const std::string path = save_build_log(build->log, log_dir);
    return {kExitKernelBuild,
            flatten(build->summary) + (path.empty() ? "" : "; full build log: " + path)};
  }
  if (const auto* cl_error = dynamic_cast<const ClError*>(&e);
      cl_error && cl_error->out_of_memory())
    return {kExitOutOfMemory, "the device refused memory: " + flatten(e.what())};
  return {kExitRuntime, flatten(e.what())};
}

}  // namespace sigcl::cl
