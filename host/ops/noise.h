#pragma once
// Gaussian noise keyed as docs/sampling.md (Philox4x32-10 + Box-Muller), on the device.
#include <cstdint>
#include <vector>

#include "host/runtime/context.h"

namespace sigcl::ops {

// The keying of one draw over a batch of windows. seed and stream are shared; window b's
// window index (within its utterance) and utterance id come from int32 device buffers [B],
// never from b, so a window's noise does not depend on its batch position.
struct NoiseKey {
  std::uint64_t seed = 0;
  std::uint32_t stream = 0;  // 0: x_T; K − i: the z of iteration i
  const cl::Buffer* window_index = nullptr;
  const cl::Buffer* utterance_id = nullptr;
};

// out[b·n + e] = N(0, 1) sample of element e (= frame·C + channel) of window b, n = W·C.
// Equal to host/ops/philox_host.h's noise_window within fp32 accuracy (~1e-6).
void noise_normal(cl::Context& ctx, const NoiseKey& key, const cl::Buffer& out, int B, int n);

// Elements per work-item of the noise kernels (16 Philox blocks), for callers sizing launches.
constexpr int kNoiseElementsPerItem = 64;

// Raw Philox4x32-10 outputs on the device, through the same vector code as the noise:
// counters holds 4 words per counter; returns 4 words per counter. For the known-answer test.
std::vector<std::uint32_t> philox_bits(cl::Context& ctx, const std::vector<std::uint32_t>& counters,
                                       std::uint64_t seed);

// Checks a NoiseKey for a batch of B windows (InputError naming `op` otherwise).
void require_noise_key(const char* op, const NoiseKey& key, int B);

}  // namespace sigcl::ops
