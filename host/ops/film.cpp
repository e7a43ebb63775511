#include "host/ops/film.h"

#include "host/ops/launch.h"

namespace sigcl::ops {

void film_concat(cl::Context& ctx, const cl::Buffer& h, const cl::Buffer& gamma_beta,
                 const cl::Buffer& c, const cl::Buffer& pe, const cl::Buffer& seq, int B, int N,
                 int d_motion, int d_cond) {
  const char* op = "film_concat";
  require_positive(op, "B", B);
  require_positive(op, "N", N);
  require_positive(op, "d_motion", d_motion);
  require(d_cond >= 0, op, "d_cond must be ≥ 0");
  const std::size_t rows = std::size_t(B) * N, D = std::size_t(d_motion) + d_cond;
  require_elements(op, "h", h, rows * d_motion);
  require_elements(op, "gamma_beta", gamma_beta, rows * 2 * d_motion);
  if (d_cond > 0) require_elements(op, "c", c, rows * d_cond);
  require_elements(op, "pe", pe, (std::size_t(N) + 1) * D);
  require_elements(op, "seq", seq, std::size_t(B) * (N + 1) * D);
  cl::Kernel& k = ctx.cached_kernel("film.cl", "film_concat_rows");
  k.args(int(rows), N, d_motion, d_cond, h, gamma_beta, c, pe, seq);
  // 16 columns per work-item: the motion part's chunks, then the condition's.
  const std::size_t chunks = (d_motion + 15) / 16 + (d_cond + 15) / 16;
  ctx.launch(k, cl::Range(chunks, rows), cl::Range(items_local(ctx.device(), 8), 1));
}

void token_row(cl::Context& ctx, const cl::Buffer& temb, int temb_row, int temb_stride,
               const cl::Buffer& gproj, const cl::Buffer& pe, const cl::Buffer& seq, int B, int N,
               int D) {
  const char* op = "token_row";
  require_positive(op, "B", B);
  require(N >= 0, op, "N must be ≥ 0");
  require_positive(op, "D", D);
  require(temb_stride == 0 || temb_stride == 1, op,
          "temb_stride = " + std::to_string(temb_stride) + ", expected 0 (shared) or 1");
  require(temb_row >= 0, op, "temb_row must be ≥ 0");
  require_elements(op, "temb", temb, (std::size_t(temb_row) + (temb_stride ? B : 1)) * D);
  require_elements(op, "gproj", gproj, std::size_t(B) * D);
  require_elements(op, "pe", pe, D);
  require_elements(op, "seq", seq, std::size_t(B) * (N + 1) * D);
  cl::Kernel& k = ctx.cached_kernel("film.cl", "token_rows");
  k.args(B, N, D, temb, temb_row, temb_stride, gproj, pe, seq);
  launch_cols_rows(ctx, k, D, B);
}

}  // namespace sigcl::ops
