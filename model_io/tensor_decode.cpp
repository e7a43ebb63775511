#include "model_io/tensor_decode.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "model_io/external_data.h"
#include "model_io/limits.h"
#include "model_io/refuse.h"

namespace sigcl::model_io {
namespace {

std::string label(const onnx::TensorProto& t) { return "tensor '" + t.name() + "'"; }

void to_host_order(std::byte* data, std::size_t bytes, std::size_t elem) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  for (std::size_t i = 0; i + elem <= bytes; i += elem) std::reverse(data + i, data + i + elem);
#else
  (void)data, (void)bytes, (void)elem;  // ONNX stores little-endian, as this host is
#endif
}

std::uint64_t parse_u64(const std::string& s, const std::string& path, const std::string& what) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (s.empty() || s[0] == '-' || *end != '\0' || errno == ERANGE)
    refuse(path, what + " is '" + s + "', expected a non-negative integer");
  return v;
}

template <typename Field>
void check_typed_count(const Field& values, std::int64_t numel,
                       const std::vector<std::int64_t>& dims, const onnx::TensorProto& t,
                       const std::string& path) {
  if (static_cast<std::int64_t>(values.size()) != numel)
    refuse(path, label(t) + " has " + std::to_string(values.size()) + " values, expected " +
                     std::to_string(numel) + " for shape " + shape_string(dims));
}

template <typename Field>
void copy_typed(const Field& values, Tensor& out) {
  if (out.bytes() != 0)
    std::memcpy(out.mutable_data(), values.data(), out.bytes());  // data() may be null
}

// Where an external tensor's bytes are, checked against the data file before anything is
// allocated for them.
ExternalRef external_ref(const onnx::TensorProto& t, std::uint64_t bytes, const std::string& path) {
  std::string location;
  std::uint64_t offset = 0;
  std::int64_t length = -1;
  for (const auto& kv : t.external_data()) {
    const std::string what = label(t) + ": external data " + kv.key();
    if (kv.key() == "location")
      location = kv.value();
    else if (kv.key() == "offset")
      offset = parse_u64(kv.value(), path, what);
    else if (kv.key() == "length")
      length = static_cast<std::int64_t>(
          std::min<std::uint64_t>(parse_u64(kv.value(), path, what), INT64_MAX));
  }
  return resolve_external(path, t.name(), location, offset, length, bytes);
}

}  // namespace

DType tensor_dtype(const onnx::TensorProto& t, const std::string& path) {
  switch (t.data_type()) {
    case onnx::TensorProto::FLOAT: return DType::f32;
    case onnx::TensorProto::INT32: return DType::i32;
    case onnx::TensorProto::INT64: return DType::i64;
    default: break;
  }
  const auto* desc = onnx::TensorProto::DataType_descriptor()->FindValueByNumber(t.data_type());
  refuse(path, label(t) + " has dtype " + (desc ? desc->name() : std::to_string(t.data_type())) +
                   ", expected FLOAT, INT32 or INT64");
}

std::vector<std::int64_t> tensor_dims(const onnx::TensorProto& t, const std::string& path) {
  if (t.dims_size() > kMaxTensorRank)
    refuse(path, label(t) + " has rank " + std::to_string(t.dims_size()) + ", at most " +
                     std::to_string(kMaxTensorRank) + " supported");
  return {t.dims().begin(), t.dims().end()};
}

std::int64_t checked_numel(const std::vector<std::int64_t>& dims, const std::string& path,
                           const std::string& tensor) {
  std::int64_t n = 1;
  for (const std::int64_t d : dims) {
    if (d < 0)
      refuse(path, "tensor '" + tensor + "' has a negative dimension in " + shape_string(dims));
    if (d != 0 && n > kMaxTensorElements / d)
      refuse(path, "tensor '" + tensor + "' of shape " + shape_string(dims) + " exceeds " +
                       std::to_string(kMaxTensorElements) + " elements");
    n *= d;
  }
  return n;
}

Decoded decode_tensor(const onnx::TensorProto& t, const std::string& path) {
  const DType dtype = tensor_dtype(t, path);
  auto dims = tensor_dims(t, path);
  const std::int64_t numel = checked_numel(dims, path, t.name());
  const std::uint64_t bytes = static_cast<std::uint64_t>(numel) * dtype_size(dtype);
  if (t.has_segment()) refuse(path, label(t) + " is segmented, which is not supported");
  // The data must be there before its storage is allocated: a small file declaring a huge
  // shape is refused without reserving memory for it.
  Decoded d;
  ExternalRef ref;
  const bool external = t.data_location() == onnx::TensorProto::EXTERNAL;
  if (external) {
    ref = external_ref(t, bytes, path);
  } else if (t.has_raw_data()) {
    if (t.raw_data().size() != bytes)
      refuse(path, label(t) + " has " + std::to_string(t.raw_data().size()) +
                       " bytes of raw_data, expected " + std::to_string(bytes) + " for " +
                       dtype_name(dtype) + " " + shape_string(dims));
  } else if (dtype == DType::f32) {
    check_typed_count(t.float_data(), numel, dims, t, path);
  } else if (dtype == DType::i32) {
    check_typed_count(t.int32_data(), numel, dims, t, path);
  } else {
    check_typed_count(t.int64_data(), numel, dims, t, path);
  }
  d.tensor = std::make_shared<Tensor>(t.name(), dtype, std::move(dims), numel);
  Tensor& out = *d.tensor;
  if (external) {
    read_external(path, t.name(), ref, out.mutable_data());
    d.external_file = ref.file.string();
    d.external_file_bytes = ref.file_bytes;
    to_host_order(out.mutable_data(), out.bytes(), dtype_size(dtype));
  } else if (t.has_raw_data()) {
    std::memcpy(out.mutable_data(), t.raw_data().data(), out.bytes());
    to_host_order(out.mutable_data(), out.bytes(), dtype_size(dtype));
  } else if (dtype == DType::f32) {
    copy_typed(t.float_data(), out);
  } else if (dtype == DType::i32) {
    copy_typed(t.int32_data(), out);
  } else {
    copy_typed(t.int64_data(), out);
  }
  return d;
}

}  // namespace sigcl::model_io
