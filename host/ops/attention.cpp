#include "host/ops/attention.h"

#include <cmath>

#include "host/common/error.h"

namespace sigcl::ops {
namespace {

constexpr int kQueriesPerItem = 32;  // ATT_QB of kernels/attention.cl (its default ATT_QV = 2)

}  // namespace

void attention(cl::Context& ctx, const AttentionArgs& a) {
  if (a.windows < 1 || a.tokens < 1 || a.heads < 1 || a.head_dim < 1)
    throw InputError("attention: windows, tokens, heads and head_dim must be ≥ 1, got " +
                     std::to_string(a.windows) + ", " + std::to_string(a.tokens) + ", " +
                     std::to_string(a.heads) + ", " + std::to_string(a.head_dim));
  if (a.head_dim > kAttentionMaxHeadDim)
    throw InputError("attention: head_dim " + std::to_string(a.head_dim) + " exceeds " +
                     std::to_string(kAttentionMaxHeadDim));
  const int D = a.heads * a.head_dim;
  const long rows = long(a.windows) * a.tokens;
  const int ld_qkv = checked_ld(a.qkv, "attention: qkv", rows, 3L * D);
  const int ld_out = checked_ld(a.out, "attention: out", rows, D);
  if (same_buffer(a.qkv, a.out)) throw InputError("attention: out must not alias qkv");

  const float q_scale = float(1.0 / std::sqrt(double(a.head_dim)) / std::log(2.0));
  cl::Kernel& k = ctx.cached_kernel("attention.cl", "attention");
  k.args(a.tokens, a.heads, a.head_dim, q_scale, *a.qkv.buffer, int(a.qkv.offset), ld_qkv,
         *a.out.buffer, int(a.out.offset), ld_out);
  const std::size_t blocks = (a.tokens + kQueriesPerItem - 1) / kQueriesPerItem;
  ctx.launch(k, cl::Range(blocks, a.heads, a.windows), cl::Range(1, 1, 1), "attention");
}

}  // namespace sigcl::ops
