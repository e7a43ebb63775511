#pragma once
// Fused multi-head self-attention over the QKV projection's output (kernels/attention.cl).
#include "host/ops/gemm_view.h"

namespace sigcl::ops {

// Head dims up to this are supported (the kernel's private arrays are sized for it).
constexpr int kAttentionMaxHeadDim = 128;

struct AttentionArgs {
  int windows = 0;  // B
  int tokens = 0;   // L, tokens per window (rows b·L … b·L + L − 1 of qkv and out)
  int heads = 0;
  int head_dim = 0;  // hd; D = heads · hd
  MatrixView qkv;   // [B·L, 3D], rows [Q | K | V] (torch in_proj order)
  MatrixView out;   // [B·L, D], head h in columns h·hd …
};

// out = softmax(Q·Kᵀ/√hd)·V per (window, head), numerically stable (online softmax).
// Bad shapes or views throw InputError; out must not alias qkv.
void attention(cl::Context& ctx, const AttentionArgs& args);

}  // namespace sigcl::ops
