#pragma once
// ONNX external data: tensor bytes kept in a separate file next to the model.
#include <cstdint>
#include <filesystem>
#include <string>

namespace sigcl::model_io {

struct ExternalRef {
  std::filesystem::path file;  // canonical, inside the model's folder
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::uint64_t file_bytes = 0;
};

// Resolves `location` against the model's folder and checks offset/length against the file.
// Absolute locations, `..` components and symlinks that lead outside the folder are refused.
// `length` < 0 means the tensor proto gave no length (the expected size is used).
ExternalRef resolve_external(const std::string& model_path, const std::string& tensor,
                             const std::string& location, std::uint64_t offset, std::int64_t length,
                             std::uint64_t expected_bytes);

// Reads ref.length bytes at ref.offset into `dst`.
void read_external(const std::string& model_path, const std::string& tensor, const ExternalRef& ref,
                   void* dst);

}  // namespace sigcl::model_io
