#include "host/runtime/pocl_env.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>

namespace sigcl::cl {
namespace {

bool writable_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  return std::filesystem::is_directory(dir, ec) && ::access(dir.c_str(), W_OK | X_OK) == 0;
}

std::filesystem::path pocl_default_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "pocl";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "pocl";
  return {};
}

}  // namespace

void ensure_pocl_cache_dir() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (const char* set = std::getenv("POCL_CACHE_DIR"); set && *set) return;
    const auto def = pocl_default_dir();
    if (!def.empty() && writable_dir(def)) return;
    const char* tmp = std::getenv("TMPDIR");
    const std::filesystem::path fallback = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                                           ("sigcl-pocl-cache-" + std::to_string(::getuid()));
    if (writable_dir(fallback)) ::setenv("POCL_CACHE_DIR", fallback.c_str(), 0);
  });
}

}  // namespace sigcl::cl
