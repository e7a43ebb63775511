// `sigcl_fuzz_replay TARGET PATH...`: runs every file under each PATH (a file or a folder,
// recursively, in name order) through the fuzz target's body once, as libFuzzer would replay
// a corpus. Exit 0 when every input was parsed or refused with an InputError; a crash, a
// sanitizer report or any other exception fails the run (run_one aborts).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/harness.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s TARGET PATH...\n", argv[0]);
    return 2;
  }
  const std::string target = argv[1];
  const sigcl::fuzz::Body body = sigcl::fuzz::find_target(target);
  if (!body) {
    std::fprintf(stderr, "sigcl_fuzz_replay: unknown target '%s'\n", target.c_str());
    return 2;
  }
  std::vector<fs::path> inputs;
  for (int i = 2; i < argc; ++i) {
    const fs::path p(argv[i]);
    if (fs::is_directory(p)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file() && e.path().filename().string()[0] != '.')
          inputs.push_back(e.path());
    } else if (fs::is_regular_file(p)) {
      inputs.push_back(p);
    } else {
      std::fprintf(stderr, "sigcl_fuzz_replay: %s is neither a file nor a folder\n", argv[i]);
      return 2;
    }
  }
  std::sort(inputs.begin(), inputs.end());
  if (inputs.empty()) {
    std::fprintf(stderr, "sigcl_fuzz_replay: no inputs for target '%s'\n", target.c_str());
    return 2;
  }
  for (const auto& path : inputs) {
    std::ifstream f(path, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(f), {}};
    std::fprintf(stderr, "%s: %s (%zu bytes)\n", target.c_str(), path.c_str(), bytes.size());
    sigcl::fuzz::run_one(body, bytes, target.c_str());
  }
  std::printf("%s: %zu inputs replayed\n", target.c_str(), inputs.size());
  return 0;
}
