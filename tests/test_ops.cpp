// Every op of the harness table against its host reference, on the test device (PoCL in CI).
// One TEST_CASE per op so ctest reports and parallelises them by name.
#include <catch2/catch.hpp>

#include "host/ops/harness.h"
#include "tests/support.h"

using namespace sigcl;

namespace {

void check_op(const std::string& name) {
  int n = 0;
  for (const auto& c : ops::all_cases()) {
    if (c.op != name) continue;
    ++n;
    const ops::OpCheck r = c.test(test::context());
    INFO(c.op << " " << c.shape << ": " << r.metric << " = " << r.error << ", tolerance "
              << r.tolerance);
    CHECK(r.passed());
  }
  CHECK(n > 0);
}

// The ops this file checks; the last test keeps it in step with the harness table.
const std::vector<std::string> kOps = {"normalize", "denormalize",
    // model and sampler ops (host/ops/cases_*.cpp of the kern branch)
    "layernorm", "add_layernorm", "gelu", "silu", "film_concat", "token_row", "embedding",
    "gather_rows", "copy_window_rows", "concat_cols", "conv1d", "noise_normal", "ddim_step",
    "handshake", "jmi_blend"};

}  // namespace

TEST_CASE("op normalize matches its reference", "[ops]") { check_op("normalize"); }
TEST_CASE("op denormalize matches its reference", "[ops]") { check_op("denormalize"); }
TEST_CASE("op layernorm matches its reference", "[ops]") { check_op("layernorm"); }
TEST_CASE("op add_layernorm matches its reference", "[ops]") { check_op("add_layernorm"); }
TEST_CASE("op gelu matches its reference", "[ops]") { check_op("gelu"); }
TEST_CASE("op silu matches its reference", "[ops]") { check_op("silu"); }
TEST_CASE("op film_concat matches its reference", "[ops]") { check_op("film_concat"); }
TEST_CASE("op token_row matches its reference", "[ops]") { check_op("token_row"); }
TEST_CASE("op embedding matches its reference", "[ops]") { check_op("embedding"); }
TEST_CASE("op gather_rows matches its reference", "[ops]") { check_op("gather_rows"); }
TEST_CASE("op copy_window_rows matches its reference", "[ops]") { check_op("copy_window_rows"); }
TEST_CASE("op concat_cols matches its reference", "[ops]") { check_op("concat_cols"); }
TEST_CASE("op conv1d matches its reference", "[ops]") { check_op("conv1d"); }
TEST_CASE("op noise_normal matches its reference", "[ops]") { check_op("noise_normal"); }
TEST_CASE("op ddim_step matches its reference", "[ops]") { check_op("ddim_step"); }
TEST_CASE("op handshake matches its reference", "[ops]") { check_op("handshake"); }
TEST_CASE("op jmi_blend matches its reference", "[ops]") { check_op("jmi_blend"); }

TEST_CASE("every op of the harness table has a test case here", "[ops]") {
  for (const auto& name : ops::op_names(ops::all_cases())) {
    INFO("op " << name << " is in the harness but not in tests/test_ops.cpp's kOps");
    CHECK(std::find(kOps.begin(), kOps.end(), name) != kOps.end());
  }
}

TEST_CASE("the ops CLI runs the table and refuses unknown ops", "[ops][cli]") {
  auto r = test::run_cli("ops test --op normalize");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Catch::Contains("normalize") && Catch::Contains("0 failed"));
  r = test::run_cli("ops test --op no_such_op");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("no_such_op") && Catch::Contains("normalize"));
  r = test::run_cli("ops perf --op denormalize --json --min-seconds 0.01");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Catch::Contains("\"peak_gflops\"") && Catch::Contains("\"seconds\""));
}
