#include "host/ops/philox_host.h"

#include <cmath>

namespace sigcl::ops {
namespace {

constexpr std::uint32_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u;
constexpr std::uint32_t kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u;

PhiloxCounter philox_round(const PhiloxCounter& c, const PhiloxKey& k) {
  const std::uint64_t p0 = std::uint64_t(kM0) * c[0], p1 = std::uint64_t(kM1) * c[2];
  return {std::uint32_t(p1 >> 32) ^ c[1] ^ k[0], std::uint32_t(p1),
          std::uint32_t(p0 >> 32) ^ c[3] ^ k[1], std::uint32_t(p0)};
}

double uniform(std::uint32_t x) { return (double(x >> 8) + 0.5) * 0x1.0p-24; }

}  // namespace

PhiloxCounter philox4x32_10(PhiloxCounter c, PhiloxKey k) {
  c = philox_round(c, k);
  for (int r = 1; r < 10; ++r) {
    k[0] += kW0;
    k[1] += kW1;
    c = philox_round(c, k);
  }
  return c;
}

PhiloxKey philox_key(std::uint64_t seed) {
  return {std::uint32_t(seed & 0xffffffffu), std::uint32_t(seed >> 32)};
}

std::array<double, 4> box_muller4(const PhiloxCounter& bits) {
  const double two_pi = 2.0 * M_PI;
  const double r0 = std::sqrt(-2.0 * std::log(uniform(bits[0])));
  const double r2 = std::sqrt(-2.0 * std::log(uniform(bits[2])));
  const double a1 = two_pi * uniform(bits[1]), a3 = two_pi * uniform(bits[3]);
  return {r0 * std::cos(a1), r0 * std::sin(a1), r2 * std::cos(a3), r2 * std::sin(a3)};
}

double noise_normal_at(std::uint64_t seed, std::uint32_t utterance, std::uint32_t window,
                       std::uint32_t stream, std::uint32_t element) {
  const auto z =
      box_muller4(philox4x32_10({element / 4, window, utterance, stream}, philox_key(seed)));
  return z[element % 4];
}

void noise_window(std::uint64_t seed, std::uint32_t utterance, std::uint32_t window,
                  std::uint32_t stream, float* out, std::size_t n) {
  const PhiloxKey key = philox_key(seed);
  for (std::size_t block = 0; block * 4 < n; ++block) {
    const auto z =
        box_muller4(philox4x32_10({std::uint32_t(block), window, utterance, stream}, key));
    for (std::size_t lane = 0; lane < 4 && block * 4 + lane < n; ++lane)
      out[block * 4 + lane] = float(z[lane]);
  }
}

}  // namespace sigcl::ops
