#pragma once
// How the linear and attention ops see their operands: a row-major matrix inside a buffer.
#include <string>

#include "host/runtime/context.h"

namespace sigcl::ops {

struct MatrixView {
  const cl::Buffer* buffer = nullptr;
  long offset = 0;  // in elements
  int ld = 0;       // elements from one row to the next; 0 = dense (the matrix's width)
};

// The view's leading dimension after checking that a rows × cols matrix fits its buffer;
// otherwise InputError naming `what` (e.g. "linear: X") and the numbers.
int checked_ld(const MatrixView& v, const std::string& what, long rows, long cols);

// Whether two views are backed by the same buffer.
bool same_buffer(const MatrixView& a, const MatrixView& b);

}  // namespace sigcl::ops
