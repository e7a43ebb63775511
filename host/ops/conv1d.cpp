#include "host/ops/conv1d.h"

#include <algorithm>

#include "host/ops/launch.h"

namespace sigcl::ops {
namespace {

// An item's register block: CONV_T output times × CONV_NV float16 vectors of output channels.
// Where registers hold 16 floats: 6 times × four vectors (24 accumulators), fewer vectors
// where the layer's padding would waste them. Where they hold 8 (AVX2's 16 registers), 3 × 2:
// 12 registers' worth, which ran the paper's stack ~1.3× faster than 6 × 4 spilling and than
// 6 × 1 (measured on an AVX2 EPYC).
struct ConvTile {
  int times, vectors;
};

ConvTile conv_tile(const cl::DeviceInfo& device, int out_channels) {
  const int wanted = out_channels > 32 ? 4 : out_channels > 16 ? 2 : 1;
  if (!device.wide_vectors()) return {3, std::min(wanted, 2)};
  return {6, wanted};
}

}  // namespace

int Conv1dShape::out_length() const {
  const int span = in_length + 2 * padding - kernel;
  return span < 0 ? 0 : span / stride + 1;
}

void conv1d(cl::Context& ctx, const cl::Buffer& x, const cl::Buffer& weight, const cl::Buffer& bias,
            const cl::Buffer& y, const Conv1dShape& s, bool silu, ConvLayout layout, int out_offset,
            int out_ld) {
  const char* op = "conv1d";
  require_positive(op, "batch", s.batch);
  require_positive(op, "in_channels", s.in_channels);
  require_positive(op, "in_length", s.in_length);
  require_positive(op, "out_channels", s.out_channels);
  require_positive(op, "kernel", s.kernel);
  require_positive(op, "stride", s.stride);
  require(s.padding >= 0, op, "padding must be ≥ 0");
  const int Lout = s.out_length();
  require(Lout > 0, op,
          "input of length " + std::to_string(s.in_length) + " is shorter than the kernel (" +
              std::to_string(s.kernel) + ", padding " + std::to_string(s.padding) + ")");
  const bool time_major = layout == ConvLayout::TimeMajor;
  if (!time_major || out_ld == 0) out_ld = s.out_channels;
  if (!time_major) out_offset = 0;
  require(out_ld >= s.out_channels && out_offset >= 0, op,
          "out_ld must be ≥ out_channels and out_offset ≥ 0");
  require_elements(op, "x", x, std::size_t(s.batch) * s.in_channels * s.in_length);
  require_elements(op, "weight", weight, std::size_t(s.out_channels) * s.in_channels * s.kernel);
  require_elements(op, "bias", bias, s.out_channels);
  const std::size_t rows = std::size_t(s.batch) * Lout;
  require_elements(
      op, "y", y,
      time_major ? out_offset + (rows - 1) * out_ld + s.out_channels : rows * s.out_channels);
  // Pack the weights tap-major with padded channels (a few hundred KiB at most, once per
  // layer and generation). The scratch buffer may be released right after the launches: OpenCL
  // keeps it alive until the enqueued kernels that use it have finished.
  const ConvTile tile = conv_tile(ctx.device(), s.out_channels);
  const int item_channels = 16 * tile.vectors;
  const std::size_t c_items = (s.out_channels + item_channels - 1) / item_channels;
  const int cout_padded = int(c_items) * item_channels;
  const int taps = s.in_channels * s.kernel;
  cl::Buffer packed = ctx.alloc((std::size_t(taps) + 1) * cout_padded * sizeof(float));
  cl::Kernel& pack = ctx.cached_kernel("conv1d.cl", "conv1d_pack");
  pack.args(s.out_channels, s.in_channels, s.kernel, cout_padded, weight, bias, packed);
  // A fixed local size (16 divides cout_padded): one PoCL compile serves every layer.
  ctx.launch(pack, cl::Range(cout_padded, std::size_t(taps) + 1), cl::Range(16, 1));
  cl::Kernel& k = ctx.cached_kernel(
      "conv1d.cl", "conv1d_block",
      "-DCONV_T=" + std::to_string(tile.times) + " -DCONV_NV=" + std::to_string(tile.vectors));
  k.args(s.in_channels, s.in_length, s.out_channels, s.kernel, s.stride, s.padding, Lout,
         silu ? 1 : 0, time_major ? 1 : 0, out_offset, out_ld, cout_padded, x, packed, y);
  const std::size_t t_items = (Lout + tile.times - 1) / tile.times;
  // Each item is a register block with loops inside, which PoCL does not vectorise across
  // items: small groups just batch items into one task.
  ctx.launch(k, cl::Range(t_items, c_items, s.batch),
             cl::Range(items_local(ctx.device(), 8), 1, 1));
}

}  // namespace sigcl::ops
