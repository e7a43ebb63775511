// The Python reference behind every golden file: its unit tests (Philox known answers,
// schedule, DDIM, Double-Take, JMI, batch invariance) pass, and the committed goldens
// regenerate from tools/make_goldens.py and tools/make_sampler_goldens.py (floats to 1e-6 of their
// largest magnitude, the rest byte for byte: other CPUs round the reference's maths differently).
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/support.h"

TEST_CASE("the Python reference passes its tests and reproduces tests/data", "[model_io][tools]") {
  const std::string log = sigcl::test::temp_dir() + "/test_reference.log";
  const std::string cmd = "cd '" SIGCL_SOURCE_DIR
                          "' && PYTHONDONTWRITEBYTECODE=1 /usr/bin/python3 "
                          "tools/test_reference.py > '" +
                          log + "' 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream output;
  output << in.rdbuf();
  INFO(output.str());
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK_THAT(output.str(), Catch::Matchers::Contains("\nOK"));
}
