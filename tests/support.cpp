#include "tests/support.h"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

namespace sigcl::test {

cl::Context& context() {
  static std::unique_ptr<cl::Context> ctx =
      std::make_unique<cl::Context>(cl::select_device(std::string()), /*profiling=*/true);
  return *ctx;
}

CliResult run_cli(const std::string& args, const std::string& env) {
  return run_command((env.empty() ? "" : "env " + env + " ") + SIGCL_CLI + " " + args);
}

CliResult run_command(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

namespace {
struct TempDirs {
  std::vector<std::filesystem::path> dirs;
  ~TempDirs() {
    std::error_code ec;
    for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
  }
};
}  // namespace

std::string temp_dir() {
  static TempDirs all;
  std::string pattern = (std::filesystem::temp_directory_path() / "sigcl-test-XXXXXX").string();
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (!mkdtemp(buf.data())) throw std::runtime_error("mkdtemp failed");
  all.dirs.emplace_back(buf.data());
  return buf.data();
}

}  // namespace sigcl::test
