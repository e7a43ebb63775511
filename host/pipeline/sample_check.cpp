#include "host/pipeline/sample_check.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include "host/runtime/failure.h"

namespace sigcl::pipeline {

void require_finite_sample(const std::vector<float>& windows, int W, int C,
                           const std::string& device) {
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < windows.size(); ++i)
    if (!std::isfinite(windows[i]) && bad++ == 0) first = i;
  if (bad == 0) return;
  const std::size_t per_window = std::size_t(W) * C;
  throw cl::NonFiniteSampleError("the device '" + device + "' produced non-finite motion (" +
                                 std::to_string(bad) + " of " + std::to_string(windows.size()) +
                                 " values, first in window " + std::to_string(first / per_window) +
                                 ", frame " + std::to_string(first % per_window / C) +
                                 ", channel " + std::to_string(first % C) +
                                 "); nothing was written. Try another device "
                                 "(sigcl devices)");
}

void poison_sample_for_tests(std::vector<float>& windows) {
  const char* env = std::getenv("SIGCL_TEST_POISON_SAMPLE");
  if (!env || windows.empty()) return;
  const unsigned long at = std::strtoul(env, nullptr, 10);
  windows[at < windows.size() ? at : 0] = std::numeric_limits<float>::quiet_NaN();
}

}  // namespace sigcl::pipeline
