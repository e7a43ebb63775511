#include "host/ops/embedding.h"

#include "host/ops/launch.h"

namespace sigcl::ops {

void gather_rows(cl::Context& ctx, const cl::Buffer& table, int V, int D, const cl::Buffer& ids,
                 int ids_offset, int n, const cl::Buffer& out, int out_offset, int out_ld) {
  const char* op = "gather_rows";
  require_positive(op, "V", V);
  require_positive(op, "D", D);
  if (out_ld == 0) out_ld = D;
  require(n >= 0 && ids_offset >= 0 && out_offset >= 0, op, "n and offsets must be ≥ 0");
  require(out_ld >= D, op,
          "out_ld = " + std::to_string(out_ld) + ", expected ≥ D = " + std::to_string(D));
  require_elements(op, "table", table, std::size_t(V) * D);
  require_elements(op, "ids", ids, std::size_t(ids_offset) + n, sizeof(cl_int));
  if (n == 0) return;
  require_elements(op, "out", out, std::size_t(out_offset) + std::size_t(n - 1) * out_ld + D);
  cl::Kernel& k = ctx.cached_kernel("embedding.cl", "gather_rows");
  k.args(n, D, V, table, ids, ids_offset, out, out_offset, out_ld);
  // 16 columns per item.
  ctx.launch(k, cl::Range((std::size_t(D) + 15) / 16, n),
             cl::Range(items_local(ctx.device(), 8), 1));
}

void embedding(cl::Context& ctx, const cl::Buffer& table, int V, int D, const cl::Buffer& ids,
               int n, const cl::Buffer& out, int out_offset, int out_ld) {
  gather_rows(ctx, table, V, D, ids, 0, n, out, out_offset, out_ld);
}

}  // namespace sigcl::ops
