#pragma once
// NumPy `.npz` archives (a zip of `<name>.npy` members, stored or deflated) through libzip.
// Members are decompressed only when asked for, and only after their declared size has been
// checked against the limits and against what the archive's compressed bytes can hold.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "host/io/npy.h"

namespace sigcl::io {

constexpr std::uint64_t kMaxNpzMemberBytes = std::uint64_t(1) << 30;  // 1 GiB uncompressed
constexpr std::size_t kMaxNpzMembers = 4096;
// Deflate cannot expand by more than ~1032:1; a member declaring more is lying (a zip bomb).
constexpr std::uint64_t kMaxDeflateRatio = 1100;

class NpzReader {
 public:
  // `bytes` is the whole archive; `origin` names it in errors.
  static NpzReader from_bytes(std::string bytes, const std::string& origin);
  static NpzReader open(const std::string& path);

  const std::string& origin() const;
  // Member names with the ".npy" suffix dropped, in archive order.
  const std::vector<std::string>& names() const;
  bool has(const std::string& name) const;
  // The array `name`; an InputError naming the file and member when absent or malformed.
  NpyArray get(const std::string& name) const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

class NpzWriter {
 public:
  // Adds (or replaces) member `name`; written as `<name>.npy`.
  void add(const std::string& name, NpyArray array);
  // The archive; deflated members unless `compress` is false (numpy's savez vs savez_compressed).
  std::string to_bytes(bool compress = true) const;
  void write(const std::string& path, bool compress = true) const;  // atomic

 private:
  std::vector<std::pair<std::string, NpyArray>> members_;
};

}  // namespace sigcl::io
