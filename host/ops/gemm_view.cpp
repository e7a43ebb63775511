#include "host/ops/gemm_view.h"

#include <climits>

#include "host/common/error.h"

namespace sigcl::ops {

int checked_ld(const MatrixView& v, const std::string& what, long rows, long cols) {
  if (!v.buffer || !*v.buffer) throw InputError(what + " has no buffer");
  const long ld = v.ld ? v.ld : cols;
  if (v.offset < 0 || ld < cols)
    throw InputError(what + " needs offset ≥ 0 and ld ≥ " + std::to_string(cols) + ", got offset " +
                     std::to_string(v.offset) + " ld " + std::to_string(ld));
  const long long last = v.offset + (long long)(rows - 1) * ld + cols;  // one past, elements
  const long long size = v.buffer->bytes() / sizeof(float);
  if (last > size)
    throw InputError(what + " [" + std::to_string(rows) + ", " + std::to_string(cols) +
                     "] at offset " + std::to_string(v.offset) + " ld " + std::to_string(ld) +
                     " overruns its buffer of " + std::to_string(size) + " floats");
  if (last > INT_MAX) throw InputError(what + " spans more than 2^31 elements");
  return int(ld);
}

bool same_buffer(const MatrixView& a, const MatrixView& b) {
  return a.buffer && b.buffer && a.buffer->get() == b.buffer->get();
}

}  // namespace sigcl::ops
