#include "host/ops/attention.h"

#include <climits>
#include <cmath>

#include "host/common/error.h"

namespace sigcl::ops {
namespace {

constexpr int kQueriesPerItem = 32;  // ATT_QB of kernels/attention.cl (its default ATT_QV = 2)

void check_view(const cl::Buffer* buf, long offset, long ld, long rows, long cols,
                const char* name) {
  const std::string what = std::string("attention: ") + name;
  if (!buf || !*buf) throw InputError(what + " has no buffer");
  if (offset < 0 || ld < cols)
    throw InputError(what + " needs offset ≥ 0 and ld ≥ " + std::to_string(cols) + ", got ld " +
                     std::to_string(ld));
  const long long last = offset + (long long)(rows - 1) * ld + cols;
  if (last > (long long)(buf->bytes() / sizeof(float)))
    throw InputError(what + " [" + std::to_string(rows) + ", " + std::to_string(cols) +
                     "] overruns its buffer of " + std::to_string(buf->bytes() / 4) + " floats");
  if (last > INT_MAX) throw InputError(what + " spans more than 2^31 elements");
}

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
  const int ld_qkv = a.qkv_ld ? a.qkv_ld : 3 * D;
  const int ld_out = a.out_ld ? a.out_ld : D;
  const long rows = long(a.windows) * a.tokens;
  check_view(a.qkv, a.qkv_offset, ld_qkv, rows, 3L * D, "qkv");
  check_view(a.out, a.out_offset, ld_out, rows, D, "out");
  if (a.qkv->get() == a.out->get()) throw InputError("attention: out must not alias qkv");

  const float q_scale = float(1.0 / std::sqrt(double(a.head_dim)) / std::log(2.0));
  cl::Kernel& k = ctx.cached_kernel("attention.cl", "attention");
  k.args(a.tokens, a.heads, a.head_dim, q_scale, *a.qkv, int(a.qkv_offset), ld_qkv, *a.out,
         int(a.out_offset), ld_out);
  const std::size_t blocks = (a.tokens + kQueriesPerItem - 1) / kQueriesPerItem;
  ctx.launch(k, cl::Range(blocks, a.heads, a.windows), cl::Range(1, 1, 1), "attention");
}

}  // namespace sigcl::ops
