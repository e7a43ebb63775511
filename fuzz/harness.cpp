#include "fuzz/harness.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <typeinfo>
#include <vector>

#include "host/common/error.h"

namespace sigcl::fuzz {
namespace {

std::map<std::string, Body>& targets() {
  static std::map<std::string, Body> all;
  return all;
}

[[noreturn]] void die(const char* target, const char* kind, const char* what) {
  std::fprintf(stderr, "sigcl fuzz target %s: %s escaped: %s\n", target, kind, what);
  std::fflush(stderr);
  std::abort();
}

}  // namespace

void run_one(Body body, std::string_view bytes, const char* target) {
  try {
    body(bytes);
  } catch (const InputError& e) {
    // The refusal every parser owes bad input: one line of reasonable length.
    const std::string_view what = e.what();
    if (what.find_first_of("\r\n") != std::string_view::npos)
      die(target, "a multi-line InputError", e.what());
    if (what.size() > 4096) die(target, "an InputError longer than 4096 bytes", e.what());
  } catch (const std::exception& e) {
    die(target, typeid(e).name(), e.what());
  } catch (...) {
    die(target, "a non-std exception", "?");
  }
}

void expect(bool ok, const char* target, const char* what) {
  if (!ok) die(target, "a broken property", what);
}

bool register_target(const char* name, Body body) {
  targets()[name] = body;
  return true;
}

Body find_target(const std::string& name) {
  const auto it = targets().find(name);
  return it == targets().end() ? nullptr : it->second;
}

const std::string& scratch_dir() {
  static const std::string dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "sigcl-fuzz-XXXXXX").string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (!::mkdtemp(buf.data())) {
      std::perror("sigcl fuzz: mkdtemp");
      std::abort();
    }
    static const std::string made = buf.data();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(made, ec);
    });
    return made;
  }();
  return dir;
}

void write_file(const std::string& path, std::string_view bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) {
    std::fprintf(stderr, "sigcl fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
}

}  // namespace sigcl::fuzz
