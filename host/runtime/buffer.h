#pragma once
// Owning handle of one cl_mem. Move-only; the allocation counts towards its context's
// current/peak device-memory figures.
#include <CL/cl.h>

#include <cstddef>
#include <memory>

namespace sigcl::cl {

struct MemoryStats {
  std::size_t current = 0;
  std::size_t peak = 0;
};

class Buffer {
 public:
  Buffer() = default;
  Buffer(cl_context context, std::size_t bytes, cl_mem_flags flags,
         std::shared_ptr<MemoryStats> stats);
  ~Buffer() { reset(); }
  Buffer(Buffer&& o) noexcept { *this = std::move(o); }
  Buffer& operator=(Buffer&& o) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  cl_mem get() const { return mem_; }
  std::size_t bytes() const { return bytes_; }
  explicit operator bool() const { return mem_ != nullptr; }
  void reset();

 private:
  cl_mem mem_ = nullptr;
  std::size_t bytes_ = 0;
  std::shared_ptr<MemoryStats> stats_;
};

}  // namespace sigcl::cl
