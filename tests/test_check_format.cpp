// tools/check-format.sh: passes a file laid out as .clang-format says, and fails (exit 1, naming
// the file and line) one that is not.
#include <catch2/catch.hpp>
#include <fstream>

#include "tests/support.h"

namespace {

const std::string kScript = std::string(SIGCL_SOURCE_DIR) + "/tools/check-format.sh";

std::string write_source(const std::string& name, const std::string& text) {
  const std::string path = sigcl::test::temp_dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("check-format passes formatted C++ and names the lines of unformatted C++", "[tools]") {
  const std::string good = write_source("good.cpp", "int twice(int x) { return 2 * x; }\n");
  const auto ok = sigcl::test::run_command(kScript + " " + good);
  INFO(ok.output);
  CHECK(ok.exit_code == 0);

  const std::string long_line =
      "int f() { return " + std::string(60, '1') + " + " + std::string(60, '2') + "; }\n";
  const std::string bad = write_source("bad.cpp", "int  g( int x ){return x;}\n" + long_line);
  const auto r = sigcl::test::run_command(kScript + " " + good + " " + bad);
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains(bad + ":1:") && Catch::Contains("1 of 2 file(s)"));
  CHECK_THAT(r.output, !Catch::Contains(good + ":"));

  CHECK(sigcl::test::run_command(kScript + " " + good + ".missing").exit_code == 2);
}
