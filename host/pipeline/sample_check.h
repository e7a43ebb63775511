#pragma once
// The last guard before any output: a device whose final sample holds NaN or ±inf (a broken
// driver or simulator, see docs/decisions.md "Exit codes") must never produce a motion file.
#include <string>
#include <vector>

namespace sigcl::pipeline {

// Throws cl::NonFiniteSampleError naming `device` and the first bad window and channel when any
// value of `windows` ([B, W, C], the one read-back of the final sample) is not finite.
void require_finite_sample(const std::vector<float>& windows, int W, int C,
                           const std::string& device);

// Test hook: when SIGCL_TEST_POISON_SAMPLE is set (to a flat index, default 0), that value of
// `windows` becomes NaN, so tests can show the guard refuses. Never set it outside tests.
void poison_sample_for_tests(std::vector<float>& windows);

}  // namespace sigcl::pipeline
