#pragma once
// Block copies between row-major matrices: column concatenation and token-row strip/insert.
#include "host/ops/row_layout.h"
#include "host/runtime/context.h"

namespace sigcl::ops {

// One side of a copy: element `offset` starts it, rows are `ld` floats apart, and window b,
// frame n is row b·layout.rows_per_window + layout.row_offset + n.
struct RowsView {
  const cl::Buffer& buffer;
  int offset = 0;
  int ld = 0;
  RowLayout layout;
};

// dst row (b, n)[0:cols] = src row (b, n)[0:cols] for b < B, n < N. src and dst must not overlap.
void copy_window_rows(cl::Context& ctx, const RowsView& src, const RowsView& dst, int B, int N,
                      int cols);

// dst[dst_offset + r·dst_ld + j] = src[src_offset + r·src_ld + j] for r < rows, j < cols.
void copy_rows(cl::Context& ctx, const cl::Buffer& src, int src_offset, int src_ld,
               const cl::Buffer& dst, int dst_offset, int dst_ld, int rows, int cols);

// c = [a | s]: a [rows, da], s [rows, ds] → c [rows, da + ds] (e.g. the local condition
// c = concat(audio features, word embeddings)).
void concat_cols(cl::Context& ctx, const cl::Buffer& a, int da, const cl::Buffer& s, int ds,
                 const cl::Buffer& c, int rows);

}  // namespace sigcl::ops
