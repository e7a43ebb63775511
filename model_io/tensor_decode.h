#pragma once
// TensorProto -> Tensor: dims checked against the limits before allocation, data taken from
// raw_data, the typed fields or external data, little-endian.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <onnx/onnx_pb.h>

#include "model_io/tensor.h"

namespace sigcl::model_io {

// The ONNX dtype as ours; InputError naming the tensor when it is none of float/int32/int64.
DType tensor_dtype(const onnx::TensorProto& t, const std::string& path);
std::vector<std::int64_t> tensor_dims(const onnx::TensorProto& t, const std::string& path);
// Product of the dims, refused past kMaxTensorElements (checked before any multiplication
// overflows).
std::int64_t checked_numel(const std::vector<std::int64_t>& dims, const std::string& path,
                           const std::string& tensor);

struct Decoded {
  std::shared_ptr<Tensor> tensor;
  std::string external_file;  // canonical path when the data was external, else empty
  std::uint64_t external_file_bytes = 0;
};

Decoded decode_tensor(const onnx::TensorProto& t, const std::string& path);

}  // namespace sigcl::model_io
