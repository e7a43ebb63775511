#pragma once
// NumPy `.npy` arrays: parsing (format versions 1–3, C or Fortran order) and writing (version 1,
// or 2 when the header needs it). Arrays are held in C order, little-endian, whatever the file.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace sigcl::io {

// The dtypes sigcl reads and writes: numpy's '<f4' '<f8' '<i4' '<i8' '|u1' '<u4' '<u8' '|b1'
// '<U<n>' (unsigned words: the sampler goldens store Philox seeds and keys as uint64/uint32).
enum class DType { f4, f8, i4, i8, u1, u4, u8, b1, unicode };

constexpr std::size_t kMaxNpyHeaderBytes = 1 << 16;            // numpy itself stays far below
constexpr std::size_t kMaxNpyElements = std::size_t(1) << 28;  // 268M elements (1 GiB of f4)
constexpr std::size_t kMaxNpyBytes = std::size_t(2) << 30;     // 2 GiB of data
constexpr std::size_t kMaxNpyDims = 16;
constexpr std::size_t kMaxNpyStringChars = 1 << 16;  // '<U<n>' with n above is refused

struct NpyArray {
  DType dtype = DType::f4;
  std::size_t item_size = 4;        // bytes per element (4·n for '<U<n>')
  std::vector<std::size_t> shape;   // empty: a 0-d scalar
  std::vector<std::uint8_t> bytes;  // C order, little-endian
  std::string origin;               // "file: member", for messages about this array

  std::size_t size() const;        // element count (1 for a 0-d array)
  std::string descr() const;       // numpy's dtype string, e.g. "<f4"
  std::string shape_text() const;  // "[T, 165]"

  // Numeric conversions (any numeric or bool dtype; as_int64 refuses non-integral floats).
  std::vector<float> as_float32() const;
  std::vector<double> as_float64() const;
  std::vector<std::int64_t> as_int64() const;
  // Non-negative integers up to 2^64 − 1 exactly (a 64-bit seed does not survive a double).
  std::vector<std::uint64_t> as_uint64() const;
  // The one element of a '<U' array (0-d or one element) as UTF-8, trailing NULs dropped.
  std::string as_string() const;
  // One numeric element (0-d or one element), as BEAT2 stores `mocap_frame_rate`.
  double as_scalar() const;

  static NpyArray from_float32(std::vector<std::size_t> shape, const std::vector<float>& values);
  static NpyArray from_float64(std::vector<std::size_t> shape, const std::vector<double>& values);
  static NpyArray from_int32(std::vector<std::size_t> shape,
                             const std::vector<std::int32_t>& values);
  static NpyArray from_int64(std::vector<std::size_t> shape,
                             const std::vector<std::int64_t>& values);
  static NpyArray from_uint8(std::vector<std::size_t> shape,
                             const std::vector<std::uint8_t>& values, bool as_bool = false);
  static NpyArray from_string(const std::string& utf8);  // a 0-d '<U<n>' array
};

// `bytes` is a whole .npy file; `origin` names it in errors.
NpyArray parse_npy(std::string_view bytes, const std::string& origin);
std::string serialize_npy(const NpyArray& array);

NpyArray load_npy(const std::string& path);
void save_npy(const std::string& path, const NpyArray& array);  // atomic

}  // namespace sigcl::io
