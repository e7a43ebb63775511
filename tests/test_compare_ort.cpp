// ONNX Runtime, PyTorch and sigcl on the same ONNX file and inputs (tools/compare_ort.py):
// all three must agree within 1e-4 relative error. Needs the .venv of tools/venv.sh, which the
// README's test command creates; without it the test fails and says so.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support.h"

TEST_CASE("sigcl, ONNX Runtime and PyTorch agree on the tiny model", "[model][ort]") {
  const std::string root = SIGCL_SOURCE_DIR, python = root + "/.venv/bin/python";
  INFO("no " << python << ": run tools/venv.sh (tools/test.sh does) to install onnxruntime");
  REQUIRE(std::filesystem::exists(python));
  const std::string log = sigcl::test::temp_dir() + "/compare.log";
  const std::string cmd = "cd '" + root + "' && PYTHONDONTWRITEBYTECODE=1 '" + python +
                          "' tools/compare_ort.py --model tests/data/tiny.onnx --batch 3 "
                          "--frames 23 --sigcl '" SIGCL_CLI "' > '" +
                          log + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream f(log);
  std::stringstream out;
  out << f.rdbuf();
  INFO(out.str());
  CHECK(rc == 0);
  CHECK_THAT(out.str(),
             Catch::Contains("onnxruntime  vs torch") && Catch::Contains("sigcl        vs torch"));
}
