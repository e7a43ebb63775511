// A device that yields non-finite motion never produces an output file: the final sample is
// checked after its one read-back, and the refusal names the device (exit code 5).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "host/pipeline/sample_check.h"
#include "host/runtime/failure.h"
#include "tests/support.h"
#include "tests/test_io_support.h"

using namespace sigcl;

TEST_CASE("sample check: finite passes, NaN or inf anywhere is refused naming the device",
          "[generate][nonfinite]") {
  const int B = 3, W = 4, C = 5;
  std::vector<float> x(std::size_t(B) * W * C, 0.25f);
  CHECK_NOTHROW(pipeline::require_finite_sample(x, W, C, "Dev"));
  x[std::size_t(2) * W * C + 1 * C + 3] = std::numeric_limits<float>::infinity();
  x.back() = std::nanf("");
  try {
    pipeline::require_finite_sample(x, W, C, "Some Device");
    FAIL("a non-finite sample was accepted");
  } catch (const cl::NonFiniteSampleError& e) {
    const std::string msg = e.what();
    CHECK(msg.find("'Some Device'") != std::string::npos);
    CHECK(msg.find("2 of 60 values") != std::string::npos);
    CHECK(msg.find("window 2, frame 1, channel 3") != std::string::npos);
    CHECK(cl::describe_failure(e).exit_code == cl::kExitNonFinite);
  }
}

TEST_CASE("generate: a poisoned final sample exits 5 naming the device, nothing written",
          "[generate][nonfinite]") {
  const std::string root = SIGCL_SOURCE_DIR, demo = root + "/demo", dir = test::temp_dir();
  const std::string args = "generate --quiet --steps 2 --model " + root +
                           "/tests/data/tiny.onnx --audio " + demo + "/speech.wav --words " + demo +
                           "/speech.TextGrid --out " + dir + "/out.npz --bvh " + dir + "/out.bvh";
  const auto r = test::run_cli(args, "SIGCL_TEST_POISON_SAMPLE=7");
  INFO(r.output);
  CHECK(r.exit_code == cl::kExitNonFinite);
  CHECK(r.output.find("non-finite motion") != std::string::npos);
  CHECK(r.output.find("'" + test::context().device().name + "'") != std::string::npos);
  CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  CHECK(test::list_dir(dir).empty());
  // The same request without the hook succeeds: the refusal came from the poisoned value.
  const auto ok = test::run_cli(args);
  INFO(ok.output);
  CHECK(ok.exit_code == 0);
}
