#include "model_io/tensor.h"

#include <cstring>
#include <new>
#include <stdexcept>

#include "model_io/limits.h"

namespace sigcl::model_io {

const char* dtype_name(DType dtype) {
  switch (dtype) {
    case DType::f32: return "float32";
    case DType::i32: return "int32";
    case DType::i64: return "int64";
  }
  return "?";
}

std::size_t dtype_size(DType dtype) { return dtype == DType::i64 ? 8 : 4; }

std::string shape_string(const std::vector<std::int64_t>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

void Tensor::AlignedFree::operator()(std::byte* p) const {
  ::operator delete[](p, std::align_val_t{kTensorAlignment});
}

Tensor::Tensor(std::string name_, DType dtype_, std::vector<std::int64_t> shape_,
               std::int64_t numel)
    : name(std::move(name_)), dtype(dtype_), shape(std::move(shape_)), numel_(numel) {
  // At least one alignment unit, so an empty tensor still has a valid, aligned pointer.
  const std::size_t n = bytes() > 0 ? bytes() : kTensorAlignment;
  storage_.reset(static_cast<std::byte*>(::operator new[](n, std::align_val_t{kTensorAlignment})));
  std::memset(storage_.get(), 0, n);
}

namespace {
template <typename T>
const T* typed(const Tensor& t, DType want) {
  if (t.dtype != want)
    throw std::logic_error("tensor '" + t.name + "' is " + dtype_name(t.dtype) + ", not " +
                           dtype_name(want));
  return reinterpret_cast<const T*>(t.data());
}
}  // namespace

const float* Tensor::f32() const { return typed<float>(*this, DType::f32); }
const std::int32_t* Tensor::i32() const { return typed<std::int32_t>(*this, DType::i32); }
const std::int64_t* Tensor::i64() const { return typed<std::int64_t>(*this, DType::i64); }

}  // namespace sigcl::model_io
