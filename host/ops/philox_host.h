#pragma once
// Host mirror of kernels/philox.cl: Philox4x32-10 (Random123) and the Box-Muller normals of
// docs/sampling.md, in float64. The reference for the device noise and for the engine's tests.
#include <array>
#include <cstddef>
#include <cstdint>

namespace sigcl::ops {

using PhiloxCounter = std::array<std::uint32_t, 4>;  // (block, window, utterance, stream)
using PhiloxKey = std::array<std::uint32_t, 2>;

// The ten-round bijection. Known answer: counter 0, key 0 → 6627e8d5 e169c58d bc57ac4c 9b00dbd8.
PhiloxCounter philox4x32_10(PhiloxCounter counter, PhiloxKey key);

// key = (seed & 0xffffffff, seed >> 32).
PhiloxKey philox_key(std::uint64_t seed);

// The four normals of one Philox output: u = ((x >> 8) + 0.5)·2^-24, then
// (r0 cos 2πu1, r0 sin 2πu1, r2 cos 2πu3, r2 sin 2πu3) with r = sqrt(−2 ln u0|u2).
std::array<double, 4> box_muller4(const PhiloxCounter& bits);

// Element e of one window's [W, C] noise (e = frame·C + channel): lane e % 4 of block e / 4.
double noise_normal_at(std::uint64_t seed, std::uint32_t utterance, std::uint32_t window,
                       std::uint32_t stream, std::uint32_t element);

// out[e] = noise_normal_at(…, e) for e < n: one window's noise, one Philox call per 4 elements.
void noise_window(std::uint64_t seed, std::uint32_t utterance, std::uint32_t window,
                  std::uint32_t stream, float* out, std::size_t n);

}  // namespace sigcl::ops
