#pragma once
// Fused multi-head self-attention over the QKV projection's output (kernels/attention.cl).
#include "host/runtime/context.h"

namespace sigcl::ops {

// Head dims up to this are supported (the kernel's private arrays are sized for it).
constexpr int kAttentionMaxHeadDim = 128;

struct AttentionArgs {
  int windows = 0;  // B
  int tokens = 0;   // L, tokens per window (rows b·L … b·L + L − 1 of qkv and out)
  int heads = 0;
  int head_dim = 0;  // hd; D = heads · hd
  const cl::Buffer* qkv = nullptr;  // [B·L, 3D] rows [Q | K | V] (torch in_proj order)
  long qkv_offset = 0;              // elements
  int qkv_ld = 0;                   // 0: 3D
  const cl::Buffer* out = nullptr;  // [B·L, D], head h in columns h·hd …
  long out_offset = 0;
  int out_ld = 0;  // 0: D
};

// out = softmax(Q·Kᵀ/√hd)·V per (window, head), numerically stable (online softmax).
// Bad shapes or views throw InputError; out must not alias qkv.
void attention(cl::Context& ctx, const AttentionArgs& args);

}  // namespace sigcl::ops
