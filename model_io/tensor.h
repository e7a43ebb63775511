#pragma once
// A named tensor copied out of the ONNX file into 64-byte-aligned host storage.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sigcl::model_io {

enum class DType { f32, i32, i64 };

const char* dtype_name(DType dtype);
std::size_t dtype_size(DType dtype);
// "[2, 3]"; "[]" for a scalar.
std::string shape_string(const std::vector<std::int64_t>& shape);

struct Tensor {
  std::string name;  // the name it was stored under (for an alias, the source's name)
  DType dtype = DType::f32;
  std::vector<std::int64_t> shape;

  // Zero-filled storage for `numel` elements; numel must already be checked against the limits.
  Tensor(std::string name, DType dtype, std::vector<std::int64_t> shape, std::int64_t numel);

  std::int64_t numel() const { return numel_; }
  std::size_t bytes() const { return static_cast<std::size_t>(numel_) * dtype_size(dtype); }
  const std::byte* data() const { return storage_.get(); }
  std::byte* mutable_data() { return storage_.get(); }
  // Typed views; each throws std::logic_error when the dtype differs.
  const float* f32() const;
  const std::int32_t* i32() const;
  const std::int64_t* i64() const;

 private:
  struct AlignedFree {
    void operator()(std::byte* p) const;
  };
  std::int64_t numel_ = 0;
  std::unique_ptr<std::byte[], AlignedFree> storage_;
};

}  // namespace sigcl::model_io
