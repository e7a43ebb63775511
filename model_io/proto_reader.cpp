#include "model_io/proto_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <cerrno>
#include <climits>
#include <cstring>

#include "model_io/limits.h"
#include "model_io/refuse.h"

namespace sigcl::model_io {
namespace {

struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

onnx::ModelProto read_model_proto(const std::string& path, std::uint64_t* file_bytes) {
  Fd f{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (f.fd < 0) refuse(path, std::string("cannot open model: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0 || !S_ISREG(st.st_mode)) refuse(path, "not a regular file");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size == 0) refuse(path, "empty file, expected an ONNX model");
  if (size > kMaxModelFileBytes)
    refuse(path, "file of " + std::to_string(size) + " bytes exceeds protobuf's limit of " +
                     std::to_string(kMaxModelFileBytes) + " (store the weights as external data)");
  *file_bytes = size;

  onnx::ModelProto proto;
  google::protobuf::io::FileInputStream raw(f.fd);
  google::protobuf::io::CodedInputStream in(&raw);
  // The default limit has varied across protobuf releases (64 MB in older ones): set it.
  in.SetTotalBytesLimit(INT_MAX);
  if (!proto.ParseFromCodedStream(&in) || !in.ConsumedEntireMessage() || raw.GetErrno() != 0)
    refuse(path, "not a valid ONNX protobuf (truncated or corrupt file)");
  if (!proto.has_graph()) refuse(path, "ONNX model has no graph");
  return proto;
}

}  // namespace sigcl::model_io
