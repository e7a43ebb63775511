// `bench/compare` on the tiny model: sigcl, ONNX Runtime and the PyTorch reference in one run,
// each with its fit and FPS per step count, and the ratios. Needs the repository's .venv
// (tools/venv.sh), as the README's test command creates it.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support.h"

using namespace sigcl;

namespace {

// The source tree, once its .venv (with onnxruntime) is there: every case here runs a Python peer.
std::string venv_root() {
  const std::string root = SIGCL_SOURCE_DIR;
  INFO("bench/compare needs " + root + "/.venv with onnxruntime: run tools/venv.sh first");
  REQUIRE(std::filesystem::exists(root + "/.venv/bin/python"));
  return root;
}

}  // namespace

TEST_CASE("bench/compare on the tiny model: every peer, fit and ratios in one run") {
  const std::string root = venv_root();

  // K = 4 is also a fit point, so the fit passes through its median (no extrapolation from
  // millisecond runs, which noise can send below zero).
  const std::string json = test::temp_dir() + "/compare.json";
  const auto r = test::run_command(root + "/bench/compare --model " + root +
                                   "/tests/data/tiny.onnx --windows 2 --steps 4 --fit-steps 1,4"
                                   " --repeats 2 --sigcl " +
                                   SIGCL_CLI + " --json " + json);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("sigcl/onnxruntime") != std::string::npos);
  CHECK(r.output.find("sigcl/pytorch") != std::string::npos);

  std::ifstream f(json);
  const auto j = nlohmann::json::parse(f);
  CHECK(j.at("format") == "sigcl-compare-1");
  const int frames = j.at("frames");
  CHECK(frames > 0);
  for (const char* peer : {"sigcl", "onnxruntime", "pytorch"}) {
    INFO(peer);
    const auto& p = j.at("peers").at(peer);
    CHECK(p.at("frames") == frames);
    CHECK(p.at("fit_runs").size() == 2);
    const auto& res = p.at("results");
    REQUIRE(res.size() == 1);
    CHECK(res[0].at("steps") == 4);
    CHECK(res[0].at("fps").get<double>() > 0);
    CHECK(res[0].at("fit_seconds").get<double>() ==
          Approx(p.at("fixed_seconds").get<double>() + 4 * p.at("per_step_seconds").get<double>()));
    if (res[0].at("source") == "direct")
      CHECK(res[0].at("fps").get<double>() == Approx(frames / res[0].at("seconds").get<double>()));
  }
  for (const char* peer : {"onnxruntime", "pytorch"}) {
    const double ratio = j.at("ratios").at(peer).at(0);
    CHECK(ratio == Approx(j["peers"]["sigcl"]["results"][0]["fps"].get<double>() /
                          j["peers"][peer]["results"][0]["fps"].get<double>()));
  }
  // Each peer's rate per step in the model's counted work, against sigcl's peak probe, and the
  // ratio to sigcl that the peak would allow (tests/test_bench.cpp checks the count itself).
  const double flops = j.at("work").at("flops_per_step");
  const double peak = j.at("work").at("peak_gflops");
  CHECK(flops > 0);
  CHECK(peak > 0);
  CHECK(r.output.find("GFLOP/s peak probe") != std::string::npos);
  for (const char* peer : {"sigcl", "onnxruntime", "pytorch"}) {
    INFO(peer);
    const auto& p = j["peers"][peer];
    const double per_step = p.at("per_step_seconds");
    if (per_step <= 0) {  // noise on millisecond runs can tilt the fit: then no rate
      CHECK(p.at("per_step_gflops").is_null());
      continue;
    }
    const double rate = p.at("per_step_gflops");
    CHECK(rate == Approx(flops / per_step / 1e9));
    CHECK(p.at("fraction_of_peak").get<double>() == Approx(rate / peak));
    if (std::string(peer) != "sigcl")
      CHECK(j.at("ceilings").at(peer).get<double>() == Approx(peak / rate));
  }
  // The widest spread of one peer's runs at one K, as the table states it.
  double widest = -1;
  for (const auto& [name, p] : j.at("peers").items())
    for (const auto& res : p.at("results"))
      if (res.at("source") == "direct" && res.at("repeats") > 1)
        widest = std::max(
            widest, res.at("max_seconds").get<double>() / res.at("min_seconds").get<double>() - 1);
  REQUIRE(widest >= 0);
  CHECK(j.at("noise").at("spread").get<double>() == Approx(widest));
  CHECK(r.output.find("widest spread of one peer's runs") != std::string::npos);
}

TEST_CASE("bench/compare --baseline: a second sigcl binary interleaved, and the load recorded") {
  const std::string root = venv_root();
  const std::string json = test::temp_dir() + "/compare_baseline.json";
  const auto r = test::run_command(root + "/bench/compare --model " + root +
                                   "/tests/data/tiny.onnx --windows 1 --steps 3 --fit-steps 1,3"
                                   " --repeats 1 --peers sigcl --sigcl " +
                                   SIGCL_CLI + " --baseline " + SIGCL_CLI + " --json " + json);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("sigcl/sigcl-baseline") != std::string::npos);
  CHECK(r.output.find("load average") != std::string::npos);
  std::ifstream f(json);
  const auto j = nlohmann::json::parse(f);
  const auto& base = j.at("peers").at("sigcl-baseline");
  CHECK(base.at("settings").at("binary") == SIGCL_CLI);
  CHECK(base.at("results").at(0).at("fps").get<double>() > 0);
  CHECK(j.at("ratios").at("sigcl-baseline").at(0).get<double>() ==
        Approx(j["peers"]["sigcl"]["results"][0]["fps"].get<double>() /
               base["results"][0]["fps"].get<double>()));
  // Two fit blocks and one direct block, each with the load before and after (Linux has it).
  const auto& blocks = j.at("load").at("blocks");
  REQUIRE(blocks.size() == 3);
  for (const auto& b : blocks) {
    CHECK(b.at("before").is_number());
    CHECK(b.at("after").is_number());
  }
}

TEST_CASE("bench/compare --baseline names the file when it is not an executable") {
  const std::string root = venv_root();
  const auto r =
      test::run_command(root + "/bench/compare --model " + root +
                        "/tests/data/tiny.onnx --peers sigcl --baseline /nonexistent/sigcl");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("--baseline /nonexistent/sigcl") != std::string::npos);
}

TEST_CASE("bench/ort_options.py: every option set timed bare and in the sampler's loop") {
  const std::string root = venv_root();
  const auto r =
      test::run_command(root + "/.venv/bin/python " + root + "/bench/ort_options.py --model " +
                        root + "/tests/data/tiny.onnx --windows 1 --steps 2 --rounds 1");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (const char* row : {"peer default", "1 thread", "no spinning", "graph basic",
                          "graph extended", "graph disabled", "parallel mode", "no arena"}) {
    INFO(row);
    CHECK(r.output.find(std::string("\n") + row + " ") != std::string::npos);
  }
  CHECK(r.output.find("loop ms/step") != std::string::npos);
  const auto bad =
      test::run_command(root + "/.venv/bin/python " + root + "/bench/ort_options.py --model " +
                        root + "/tests/data/tiny.onnx --steps 0");
  CHECK(bad.exit_code == 2);
}

TEST_CASE("bench/ort_options.py --sets: the peer's own set and the named ones, or a refusal") {
  const std::string root = venv_root();
  const std::string cmd = root + "/.venv/bin/python " + root + "/bench/ort_options.py --model " +
                          root + "/tests/data/tiny.onnx --windows 1 --steps 2 --rounds 1 --sets ";
  const auto r = test::run_command(cmd + "'graph extended,no arena'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (const char* row : {"peer default", "graph extended", "no arena"})
    CHECK(r.output.find(std::string("\n") + row + " ") != std::string::npos);
  CHECK(r.output.find("\n1 thread ") == std::string::npos);
  const auto bad = test::run_command(cmd + "'graph fancy'");
  CHECK(bad.exit_code == 2);
  CHECK(bad.output.find("unknown option set(s) graph fancy") != std::string::npos);
}

TEST_CASE(
    "bench/ort_profile.py: ONNX Runtime's kernel time per operator type, shares summing to 1") {
  const std::string root = venv_root();
  const std::string json = test::temp_dir() + "/ort_profile.json";
  const std::string cmd = root + "/.venv/bin/python " + root + "/bench/ort_profile.py --model " +
                          root + "/tests/data/tiny.onnx --windows 2";
  const auto r = test::run_command(cmd + " --calls 2 --json " + json);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("\nMatMul ") != std::string::npos);
  std::ifstream f(json);
  const auto j = nlohmann::json::parse(f);
  CHECK(j.at("format") == "sigcl-ort-profile-1");
  CHECK(j.at("wall_ms_per_call").get<double>() > 0);
  double ms = 0, share = 0;
  for (const auto& op : j.at("ops")) {
    ms += op.at("ms_per_call").get<double>();
    share += op.at("share").get<double>();
  }
  CHECK(ms == Approx(j.at("kernel_ms_per_call").get<double>()));
  CHECK(share == Approx(1.0));
  CHECK(test::run_command(cmd + " --calls 0").exit_code == 2);
}
