#include "host/runtime/buffer.h"

#include <algorithm>
#include <string>

#include "host/runtime/cl_check.h"

namespace sigcl::cl {

Buffer::Buffer(cl_context context, std::size_t bytes, cl_mem_flags flags,
               std::shared_ptr<MemoryStats> stats)
    : bytes_(bytes), stats_(std::move(stats)) {
  // A zero-byte cl_mem is invalid in OpenCL; keep one float so empty tensors stay uniform.
  const std::size_t alloc = std::max<std::size_t>(bytes, 4);
  cl_int err = CL_SUCCESS;
  mem_ = clCreateBuffer(context, flags, alloc, nullptr, &err);
  if (err != CL_SUCCESS)
    throw_cl_error(err, "clCreateBuffer", __FILE__, __LINE__,
                   "while allocating " + std::to_string(alloc) + " bytes on the device");
  if (stats_) {
    stats_->current += bytes_;
    stats_->peak = std::max(stats_->peak, stats_->current);
  }
}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
  if (this != &o) {
    reset();
    mem_ = o.mem_;
    bytes_ = o.bytes_;
    stats_ = std::move(o.stats_);
    o.mem_ = nullptr;
    o.bytes_ = 0;
  }
  return *this;
}

void Buffer::reset() {
  if (mem_) {
    clReleaseMemObject(mem_);
    if (stats_) stats_->current -= bytes_;
  }
  mem_ = nullptr;
  bytes_ = 0;
  stats_.reset();
}

}  // namespace sigcl::cl
