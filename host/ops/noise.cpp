#include "host/ops/noise.h"

#include "host/ops/launch.h"
#include "host/ops/philox_host.h"

namespace sigcl::ops {

void require_noise_key(const char* op, const NoiseKey& key, int B) {
  require(key.window_index && key.utterance_id, op,
          "the noise key needs window_index and utterance_id device buffers");
  require_elements(op, "window_index", *key.window_index, B, sizeof(cl_int));
  require_elements(op, "utterance_id", *key.utterance_id, B, sizeof(cl_int));
}

std::vector<std::uint32_t> philox_bits(cl::Context& ctx, const std::vector<std::uint32_t>& counters,
                                       std::uint64_t seed) {
  require(counters.size() % 4 == 0, "philox_bits", "counters must hold 4 words each");
  const int n = int(counters.size() / 4);
  if (n == 0) return {};
  const PhiloxKey k = philox_key(seed);
  const cl_uint2 k2 = {{k[0], k[1]}};
  cl::Buffer in = ctx.upload(counters), out = ctx.alloc(counters.size() * sizeof(std::uint32_t));
  cl::Kernel& kernel = ctx.cached_kernel("noise.cl", "philox_bits");
  kernel.args(n, k2, in, out);
  ctx.launch(kernel, cl::Range((n + 15) / 16), cl::Range(items_local(ctx.device(), 1)));
  return ctx.download<std::uint32_t>(out, counters.size());
}

void noise_normal(cl::Context& ctx, const NoiseKey& key, const cl::Buffer& out, int B, int n) {
  const char* op = "noise_normal";
  require(B >= 0 && n >= 0, op, "B and n must be ≥ 0");
  if (B == 0 || n == 0) return;
  require_noise_key(op, key, B);
  require_elements(op, "out", out, std::size_t(B) * n);
  const PhiloxKey k = philox_key(key.seed);
  const cl_uint2 k2 = {{k[0], k[1]}};
  cl::Kernel& kernel = ctx.cached_kernel("noise.cl", "noise_normal_windows");
  kernel.args(n, key.stream, k2, *key.window_index, *key.utterance_id, out);
  const std::size_t items = (std::size_t(n) + kNoiseElementsPerItem - 1) / kNoiseElementsPerItem;
  ctx.launch(kernel, cl::Range(items, B), cl::Range(items_local(ctx.device(), 8), 1));
}

}  // namespace sigcl::ops
