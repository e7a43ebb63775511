#include "model_io/external_data.h"

#include <fstream>

#include "model_io/refuse.h"

namespace sigcl::model_io {

namespace fs = std::filesystem;

namespace {

bool inside(const fs::path& folder, const fs::path& file) {
  auto f = file.begin();
  for (auto d = folder.begin(); d != folder.end(); ++d, ++f)
    if (f == file.end() || *d != *f) return false;
  return f != file.end();
}

}  // namespace

ExternalRef resolve_external(const std::string& model_path, const std::string& tensor,
                             const std::string& location, std::uint64_t offset, std::int64_t length,
                             std::uint64_t expected_bytes) {
  const std::string what = "tensor '" + tensor + "': external data '" + location + "'";
  const fs::path loc(location);
  if (location.empty()) refuse(model_path, what + " has an empty location");
  if (loc.is_absolute())
    refuse(model_path, what + " is an absolute path, expected one relative to the model's folder");
  for (const auto& part : loc)
    if (part == "..")
      refuse(model_path, what + " uses '..', expected a path inside the model's folder");

  std::error_code ec;
  const fs::path folder = fs::canonical(fs::absolute(model_path).parent_path(), ec);
  if (ec) refuse(model_path, "cannot resolve the model's folder: " + ec.message());
  const fs::path file = fs::canonical(folder / loc, ec);
  if (ec) refuse(model_path, what + " cannot be opened: " + ec.message());
  if (!inside(folder, file))
    refuse(model_path, what + " resolves to " + file.string() + ", outside the model's folder");
  if (!fs::is_regular_file(file, ec)) refuse(model_path, what + " is not a regular file");

  ExternalRef ref;
  ref.file = file;
  ref.file_bytes = fs::file_size(file, ec);
  if (ec) refuse(model_path, what + " cannot be sized: " + ec.message());
  ref.offset = offset;
  ref.length = length < 0 ? expected_bytes : static_cast<std::uint64_t>(length);
  if (ref.length != expected_bytes)
    refuse(model_path, what + " has length " + std::to_string(ref.length) + ", expected " +
                           std::to_string(expected_bytes) + " bytes for the tensor's shape");
  if (ref.offset > ref.file_bytes || ref.length > ref.file_bytes - ref.offset)
    refuse(model_path, what + ": offset " + std::to_string(ref.offset) + " + length " +
                           std::to_string(ref.length) + " exceeds the file's " +
                           std::to_string(ref.file_bytes) + " bytes");
  return ref;
}

void read_external(const std::string& model_path, const std::string& tensor, const ExternalRef& ref,
                   void* dst) {
  std::ifstream in(ref.file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(ref.offset));
  in.read(static_cast<char*>(dst), static_cast<std::streamsize>(ref.length));
  if (!in || static_cast<std::uint64_t>(in.gcount()) != ref.length)
    refuse(model_path, "tensor '" + tensor + "': cannot read " + std::to_string(ref.length) +
                           " bytes of external data from " + ref.file.string());
}

}  // namespace sigcl::model_io
