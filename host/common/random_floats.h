#pragma once
// Deterministic inputs: n floats uniform in [lo, hi) from `seed` (mt19937), for op checks and
// for the GEMM tuning's timed runs.
#include <random>
#include <vector>

namespace sigcl {

inline std::vector<float> random_floats(std::size_t n, unsigned seed, float lo = -1.0f,
                                        float hi = 1.0f) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> dist(lo, hi);
  std::vector<float> v(n);
  for (auto& x : v) x = dist(gen);
  return v;
}

}  // namespace sigcl
