#include "host/ops/launch.h"

#include "host/common/error.h"

namespace sigcl::ops {

std::size_t contiguous_local(std::size_t n) {
  std::size_t l = 8;
  while (l < n && l < 128) l *= 2;
  return l;
}

void launch_cols_rows(cl::Context& ctx, const cl::Kernel& k, std::size_t cols, std::size_t rows,
                      std::size_t planes) {
  const std::size_t l = contiguous_local(cols);
  if (planes == 1)
    ctx.launch(k, cl::Range(cols, rows), cl::Range(l, 1));
  else
    ctx.launch(k, cl::Range(cols, rows, planes), cl::Range(l, 1, 1));
}

void require(bool ok, const char* op, const std::string& what) {
  if (!ok) throw InputError(std::string(op) + ": " + what);
}

void require_positive(const char* op, const char* field, long value) {
  require(value > 0, op, std::string(field) + " = " + std::to_string(value) + ", expected > 0");
}

void require_elements(const char* op, const char* field, const cl::Buffer& buffer,
                      std::size_t count, std::size_t element_bytes) {
  const std::size_t need = count * element_bytes;
  require(buffer && buffer.bytes() >= need, op,
          std::string(field) + " holds " + std::to_string(buffer.bytes()) +
              " bytes, expected at least " + std::to_string(need));
}

}  // namespace sigcl::ops
