#pragma once
// Where the frames of a batch of windows live in a row-major [rows, C] motion buffer.
//
// Window b, frame n is row b·rows_per_window + row_offset + n. {N, 0} is a plain [B, N, C];
// {N+1, 1} is a [B, N+1, C] GEMM output that still has each window's token row first, so the
// sampler reads x0_hat straight out of motion_out without a copy.
namespace sigcl::ops {

struct RowLayout {
  int rows_per_window = 0;
  int row_offset = 0;

  static RowLayout plain(int frames) { return {frames, 0}; }
  static RowLayout with_token(int frames) { return {frames + 1, 1}; }
  // Rows a buffer of `windows` windows in this layout spans.
  long rows(int windows) const { return long(windows) * rows_per_window; }
};

// Throws InputError (naming op and field) unless `frames` frames fit in each window's rows.
void require_layout(const char* op, const char* field, const RowLayout& layout, int frames);

}  // namespace sigcl::ops
