#include "host/ops/slices.h"

#include "host/ops/launch.h"

namespace sigcl::ops {
namespace {

void require_view(const char* op, const char* field, const RowsView& v, int B, int N, int cols) {
  require(v.offset >= 0 && v.ld >= cols, op,
          std::string(field) + ": offset must be ≥ 0 and ld ≥ cols = " + std::to_string(cols));
  require_layout(op, field, v.layout, N);
  const std::size_t last_row =
      std::size_t(B - 1) * v.layout.rows_per_window + v.layout.row_offset + N - 1;
  require_elements(op, field, v.buffer, std::size_t(v.offset) + last_row * v.ld + cols);
}

}  // namespace

void copy_window_rows(cl::Context& ctx, const RowsView& src, const RowsView& dst, int B, int N,
                      int cols) {
  const char* op = "copy_window_rows";
  require(B >= 0 && N >= 0 && cols >= 0, op, "B, N and cols must be ≥ 0");
  if (B == 0 || N == 0 || cols == 0) return;
  require_view(op, "src", src, B, N, cols);
  require_view(op, "dst", dst, B, N, cols);
  cl::Kernel& k = ctx.cached_kernel("slices.cl", "copy_window_rows");
  k.args(B, N, cols, src.buffer, src.offset, src.ld, src.layout.rows_per_window,
         src.layout.row_offset, dst.buffer, dst.offset, dst.ld, dst.layout.rows_per_window,
         dst.layout.row_offset);
  launch_cols_rows(ctx, k, cols, N, B);
}

void copy_rows(cl::Context& ctx, const cl::Buffer& src, int src_offset, int src_ld,
               const cl::Buffer& dst, int dst_offset, int dst_ld, int rows, int cols) {
  copy_window_rows(ctx, {src, src_offset, src_ld, RowLayout::plain(rows)},
                   {dst, dst_offset, dst_ld, RowLayout::plain(rows)}, 1, rows, cols);
}

void concat_cols(cl::Context& ctx, const cl::Buffer& a, int da, const cl::Buffer& s, int ds,
                 const cl::Buffer& c, int rows) {
  copy_rows(ctx, a, 0, da, c, 0, da + ds, rows, da);
  copy_rows(ctx, s, 0, ds, c, da, da + ds, rows, ds);
}

}  // namespace sigcl::ops
