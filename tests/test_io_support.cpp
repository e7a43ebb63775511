#include "tests/test_io_support.h"

#include <sndfile.h>
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "host/common/error.h"
#include "host/io/npz.h"

namespace sigcl::test {

std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool file_exists(const std::string& path) { return std::filesystem::exists(path); }

std::vector<std::string> list_dir(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  return names;
}

std::string write_sound(const std::string& path, int format, int rate, int channels,
                        const std::vector<float>& frames) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = format;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  REQUIRE(f != nullptr);
  sf_command(f, SFC_SET_CLIPPING, nullptr, SF_FALSE);
  REQUIRE(sf_writef_float(f, frames.data(), static_cast<sf_count_t>(frames.size() / channels)) ==
          static_cast<sf_count_t>(frames.size() / channels));
  sf_close(f);
  return path;
}

std::string clip_npz(int n_frames, double fps, const std::function<double(int, int)>& pose,
                     int width, const std::string& rate_key, bool with_trans) {
  std::vector<double> p(static_cast<std::size_t>(n_frames) * width);
  for (int t = 0; t < n_frames; ++t)
    for (int c = 0; c < width; ++c) p[static_cast<std::size_t>(t) * width + c] = pose(t, c);
  io::NpzWriter npz;
  npz.add("poses", io::NpyArray::from_float64(
                       {static_cast<std::size_t>(n_frames), static_cast<std::size_t>(width)}, p));
  if (with_trans)
    npz.add("trans", io::NpyArray::from_float64(
                         {static_cast<std::size_t>(n_frames), 3},
                         std::vector<double>(static_cast<std::size_t>(n_frames) * 3, 0.0)));
  if (!rate_key.empty()) npz.add(rate_key, io::NpyArray::from_float64({}, {fps}));
  return npz.to_bytes();
}

std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void check_input_error(const std::function<void()>& f, const std::vector<std::string>& parts) {
  const std::string msg = input_error_of(f);
  INFO("message: " << msg);
  REQUIRE(!msg.empty());
  CHECK(msg.find('\n') == std::string::npos);
  for (const auto& p : parts) {
    INFO("expected to contain: " << p);
    CHECK(msg.find(p) != std::string::npos);
  }
}

CliResult run_numpy(const std::string& code) {
  const std::string cmd = "/usr/bin/python3 -c \"import numpy as np; " + code + "\" 2>&1";
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string source_path(const std::string& relative) {
  return std::string(SIGCL_SOURCE_DIR) + "/" + relative;
}

}  // namespace sigcl::test
