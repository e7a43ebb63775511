#pragma once
// 1-D convolution (torch.nn.Conv1d semantics, zero padding) with bias and optional fused SiLU:
// the audio encoder over the raw waveform.
#include "host/runtime/context.h"

namespace sigcl::ops {

struct Conv1dShape {
  int batch = 1;
  int in_channels = 1;
  int in_length = 0;
  int out_channels = 1;
  int kernel = 1;
  int stride = 1;
  int padding = 0;
  // floor((Lin + 2·pad − K) / stride) + 1; ≤ 0 when the input is shorter than the kernel.
  int out_length() const;
};

enum class ConvLayout {
  ChannelsFirst,  // y [B, Cout, Lout], the input layout of the next conv
  TimeMajor,      // y[out_offset + (b·Lout + t)·out_ld + co]: [B, Lout, Cout] or a column slice
};

// y = conv1d(x, weight) + bias, then SiLU when `silu`. x [B, Cin, Lin] channels-first,
// weight [Cout, Cin, K] as torch stores it, bias [Cout]. For TimeMajor, out_ld = 0 means Cout.
void conv1d(cl::Context& ctx, const cl::Buffer& x, const cl::Buffer& weight, const cl::Buffer& bias,
            const cl::Buffer& y, const Conv1dShape& shape, bool silu,
            ConvLayout layout = ConvLayout::ChannelsFirst, int out_offset = 0, int out_ld = 0);

}  // namespace sigcl::ops
