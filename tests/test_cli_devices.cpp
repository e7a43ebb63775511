// `sigcl devices`: exactly one device is marked the default, also among identical devices.
#include <catch2/catch.hpp>
#include <string>

#include "tests/support.h"

namespace {

int count_defaults(const std::string& text) {
  const std::string mark = "(default)";
  int n = 0;
  for (auto at = text.find(mark); at != std::string::npos; at = text.find(mark, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("sigcl devices marks one default among two identical PoCL devices", "[cli]") {
  // PoCL lists one pthread device per name given: two devices with the same name.
  const auto r = sigcl::test::run_cli("devices", "POCL_DEVICES='pthread pthread' SIGCL_DEVICE=");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  REQUIRE(r.output.find("[1] ") != std::string::npos);  // both devices listed
  CHECK(count_defaults(r.output) == 1);
  CHECK(r.output.find("[0] ") < r.output.find("(default)"));
  CHECK(r.output.find("(default)") < r.output.find("[1] "));  // the first one (no GPU here)
}
