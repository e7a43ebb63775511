#pragma once
// One fuzz target per parser (fuzz/README.md). Each fuzz_<target>.cpp defines its body with
// SIGCL_FUZZ_TARGET(<target>) and is built two ways:
//  - with libFuzzer (-DSIGCL_FUZZ=ON, clang): one binary per target, LLVMFuzzerTestOneInput;
//  - into `sigcl_fuzz_replay` of every other build, which runs the committed corpus and the
//    regression inputs through the same bodies (a ctest per target).
// Bad input must end in an InputError; anything else (another exception, a crash, a sanitizer
// report, a leak, a hang, unbounded memory) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace sigcl::fuzz {

using Body = void (*)(std::string_view bytes);

// Runs `body` on one input: an InputError is the expected refusal; any other exception is
// reported (with its message) and aborts, so libFuzzer and the replay both count it as a crash.
void run_one(Body body, std::string_view bytes, const char* target);

// Registration for the replay driver (a no-op table in libFuzzer builds).
bool register_target(const char* name, Body body);
Body find_target(const std::string& name);

// A private folder for this process (created on first use, removed at exit) where harnesses
// that need files on disk (a model beside its external data, a gesture bank) write them.
const std::string& scratch_dir();
// Writes `bytes` to `path`, replacing it; aborts on failure (the harness's own fault).
void write_file(const std::string& path, std::string_view bytes);

// A property every accepted input must have (the parser's own contract); aborts when broken.
void expect(bool ok, const char* target, const char* what);

}  // namespace sigcl::fuzz

#define SIGCL_FUZZ_CONCAT2(a, b) a##b
#define SIGCL_FUZZ_CONCAT(a, b) SIGCL_FUZZ_CONCAT2(a, b)

#ifdef SIGCL_LIBFUZZER
#define SIGCL_FUZZ_TARGET(name)                                                                 \
  static void sigcl_fuzz_body_##name(std::string_view bytes);                                   \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {           \
    ::sigcl::fuzz::run_one(sigcl_fuzz_body_##name,                                              \
                           std::string_view(reinterpret_cast<const char*>(data), size), #name); \
    return 0;                                                                                   \
  }                                                                                             \
  static void sigcl_fuzz_body_##name(std::string_view bytes)
#else
#define SIGCL_FUZZ_TARGET(name)                                      \
  static void sigcl_fuzz_body_##name(std::string_view bytes);        \
  [[maybe_unused]] static const bool sigcl_fuzz_registered_##name =  \
      ::sigcl::fuzz::register_target(#name, sigcl_fuzz_body_##name); \
  static void sigcl_fuzz_body_##name(std::string_view bytes)
#endif
