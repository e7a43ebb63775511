#pragma once
// Parses an .onnx file into libonnx's ModelProto, within protobuf's 2 GiB message limit.
#include <cstdint>
#include <string>

#include <onnx/onnx_pb.h>

namespace sigcl::model_io {

// Throws InputError for a missing, oversized, truncated or non-protobuf file.
onnx::ModelProto read_model_proto(const std::string& path, std::uint64_t* file_bytes);

}  // namespace sigcl::model_io
