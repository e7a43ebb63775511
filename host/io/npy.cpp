#include "host/io/npy.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "host/io/atomic_file.h"
#include "host/io/input_file.h"
#include "host/io/utf.h"

namespace sigcl::io {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicLen = 6;

// ---- the header: a Python dict literal, {'descr': '<f4', 'fortran_order': False, 'shape': (2, 3),
// }

struct Header {
  std::string descr;
  bool fortran = false;
  std::vector<std::size_t> shape;
  bool has_descr = false, has_order = false, has_shape = false;
};

class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& origin) : s_(text), origin_(origin) {}

  Header parse() {
    Header h;
    expect('{');
    while (true) {
      skip_ws();
      if (peek() == '}') break;
      const std::string key = string_literal();
      expect(':');
      skip_ws();
      if (key == "descr") {
        h.descr = string_literal();
        h.has_descr = true;
      } else if (key == "fortran_order") {
        h.fortran = boolean();
        h.has_order = true;
      } else if (key == "shape") {
        h.shape = tuple();
        h.has_shape = true;
      } else {
        fail("unexpected header key " + io::quoted(key) +
             " (expected descr, fortran_order, shape)");
      }
      skip_ws();
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      if (peek() != '}') fail("expected ',' or '}' in the header");
    }
    if (!h.has_descr || !h.has_order || !h.has_shape)
      fail("header lacks one of 'descr', 'fortran_order', 'shape'");
    return h;
  }

 private:
  [[noreturn]] void fail(const std::string& what) { fail_input(origin_, "npy header: " + what); }
  char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  void skip_ws() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n')) ++pos_;
  }
  void expect(char c) {
    skip_ws();
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  std::string string_literal() {
    skip_ws();
    const char q = peek();
    if (q != '\'' && q != '"') fail("expected a quoted string");
    const auto end = s_.find(q, pos_ + 1);
    if (end == std::string_view::npos) fail("unterminated string");
    std::string out(s_.substr(pos_ + 1, end - pos_ - 1));
    pos_ = end + 1;
    return out;
  }
  bool boolean() {
    if (s_.substr(pos_, 4) == "True") {
      pos_ += 4;
      return true;
    }
    if (s_.substr(pos_, 5) == "False") {
      pos_ += 5;
      return false;
    }
    fail("fortran_order: expected True or False");
  }
  std::vector<std::size_t> tuple() {
    expect('(');
    std::vector<std::size_t> dims;
    while (true) {
      skip_ws();
      if (peek() == ')') break;
      if (peek() < '0' || peek() > '9') fail("shape: expected a non-negative integer");
      std::size_t v = 0;
      while (peek() >= '0' && peek() <= '9') {
        v = v * 10 + static_cast<std::size_t>(peek() - '0');
        if (v > kMaxNpyElements)
          fail("shape: dimension larger than " + std::to_string(kMaxNpyElements));
        ++pos_;
      }
      dims.push_back(v);
      if (dims.size() > kMaxNpyDims)
        fail("shape: more than " + std::to_string(kMaxNpyDims) + " dimensions");
      skip_ws();
      if (peek() == ',')
        ++pos_;
      else if (peek() != ')')
        fail("shape: expected ',' or ')'");
    }
    ++pos_;
    return dims;
  }

  std::string_view s_;
  const std::string& origin_;
  std::size_t pos_ = 0;
};

// '<f4' -> dtype and item size.
void parse_descr(const std::string& d, NpyArray& a, const std::string& origin) {
  auto refuse = [&](const std::string& why) {
    fail_input(origin, "dtype " + io::quoted(d) + " " + why +
                           " (supported: <f4 <f8 <i4 <i8 |u1 <u4 <u8 |b1 <U)");
  };
  if (d.size() < 2) refuse("is not supported");
  const char order = d[0];
  const std::string kind = d.substr(1);
  if (order == '>') refuse("is big-endian, which is not supported");
  if (order != '<' && order != '|' && order != '=') refuse("is not supported");
  if (kind == "f4")
    a.dtype = DType::f4, a.item_size = 4;
  else if (kind == "f8")
    a.dtype = DType::f8, a.item_size = 8;
  else if (kind == "i4")
    a.dtype = DType::i4, a.item_size = 4;
  else if (kind == "i8")
    a.dtype = DType::i8, a.item_size = 8;
  else if (kind == "u1")
    a.dtype = DType::u1, a.item_size = 1;
  else if (kind == "u4")
    a.dtype = DType::u4, a.item_size = 4;
  else if (kind == "u8")
    a.dtype = DType::u8, a.item_size = 8;
  else if (kind == "b1")
    a.dtype = DType::b1, a.item_size = 1;
  else if (kind[0] == 'U') {
    std::size_t n = 0;
    for (std::size_t i = 1; i < kind.size(); ++i) {
      if (kind[i] < '0' || kind[i] > '9' || n > kMaxNpyStringChars) refuse("is not supported");
      n = n * 10 + static_cast<std::size_t>(kind[i] - '0');
    }
    if (n == 0 || n > kMaxNpyStringChars) refuse("has an unsupported string length");
    a.dtype = DType::unicode;
    a.item_size = 4 * n;
  } else if (kind[0] == 'O') {
    refuse("holds Python objects (pickles), which sigcl never loads");
  } else {
    refuse("is not supported");
  }
}

// Fortran (column-major) element order to C order.
std::vector<std::uint8_t> fortran_to_c(const std::vector<std::uint8_t>& src,
                                       const std::vector<std::size_t>& shape, std::size_t item) {
  std::vector<std::uint8_t> dst(src.size());
  const std::size_t d = shape.size();
  std::vector<std::size_t> stride_f(d, 1), idx(d, 0);
  for (std::size_t k = 1; k < d; ++k) stride_f[k] = stride_f[k - 1] * shape[k - 1];
  const std::size_t n = src.size() / item;
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t f = 0;
    for (std::size_t k = 0; k < d; ++k) f += idx[k] * stride_f[k];
    std::memcpy(&dst[c * item], &src[f * item], item);
    for (std::size_t k = d; k-- > 0;) {  // next C-order multi-index
      if (++idx[k] < shape[k]) break;
      idx[k] = 0;
    }
  }
  return dst;
}

template <typename T>
T load_le(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);  // the hosts sigcl targets are little-endian
  return v;
}

template <typename Out>
std::vector<Out> convert(const NpyArray& a, bool integral_only) {
  const std::size_t n = a.size();
  std::vector<Out> out(n);
  const std::uint8_t* p = a.bytes.data();
  for (std::size_t i = 0; i < n; ++i) {
    double v = 0;
    switch (a.dtype) {
      case DType::f4: v = load_le<float>(p + 4 * i); break;
      case DType::f8: v = load_le<double>(p + 8 * i); break;
      case DType::i4: v = load_le<std::int32_t>(p + 4 * i); break;
      case DType::i8: {
        const auto x = load_le<std::int64_t>(p + 8 * i);
        if constexpr (std::is_integral_v<Out>) {
          if (std::is_unsigned_v<Out> && x < 0)
            fail_input(a.origin, "element " + std::to_string(i) + " is negative");
          out[i] = static_cast<Out>(x);
          continue;
        }
        v = static_cast<double>(x);
        break;
      }
      case DType::u1: v = p[i]; break;
      case DType::u4: v = load_le<std::uint32_t>(p + 4 * i); break;
      case DType::u8: {
        const auto x = load_le<std::uint64_t>(p + 8 * i);
        if constexpr (std::is_integral_v<Out>) {
          if (std::is_signed_v<Out> && x > std::uint64_t(std::numeric_limits<std::int64_t>::max()))
            fail_input(a.origin, "element " + std::to_string(i) + " exceeds the int64 range");
          out[i] = static_cast<Out>(x);
          continue;
        }
        v = static_cast<double>(x);
        break;
      }
      case DType::b1: v = p[i] != 0; break;
      case DType::unicode:
        fail_input(a.origin, "expected a numeric array, got strings (" + a.descr() + ")");
    }
    if (integral_only && !(std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 9.2e18))
      fail_input(a.origin,
                 "expected integers, element " + std::to_string(i) + " is " + number_text(v));
    if (std::is_unsigned_v<Out> && v < 0)
      fail_input(a.origin, "expected non-negative integers, element " + std::to_string(i) + " is " +
                               number_text(v));
    out[i] = static_cast<Out>(v);
  }
  return out;
}

template <typename T>
NpyArray make(DType dtype, std::vector<std::size_t> shape, const std::vector<T>& values) {
  NpyArray a;
  a.dtype = dtype;
  a.item_size = sizeof(T);
  a.shape = std::move(shape);
  if (a.size() != values.size())
    throw std::invalid_argument("NpyArray: shape " + a.shape_text() + " does not hold " +
                                std::to_string(values.size()) + " values");
  a.bytes.resize(values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(a.bytes.data(), values.data(), a.bytes.size());
  return a;
}

}  // namespace

std::size_t NpyArray::size() const {
  std::size_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

std::string NpyArray::descr() const {
  switch (dtype) {
    case DType::f4: return "<f4";
    case DType::f8: return "<f8";
    case DType::i4: return "<i4";
    case DType::i8: return "<i8";
    case DType::u1: return "|u1";
    case DType::u4: return "<u4";
    case DType::u8: return "<u8";
    case DType::b1: return "|b1";
    case DType::unicode: return "<U" + std::to_string(item_size / 4);
  }
  return "?";
}

std::string NpyArray::shape_text() const {
  std::string s = "[";
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
  return s + "]";
}

std::vector<float> NpyArray::as_float32() const { return convert<float>(*this, false); }
std::vector<double> NpyArray::as_float64() const { return convert<double>(*this, false); }
std::vector<std::int64_t> NpyArray::as_int64() const { return convert<std::int64_t>(*this, true); }
std::vector<std::uint64_t> NpyArray::as_uint64() const {
  return convert<std::uint64_t>(*this, true);
}

std::string NpyArray::as_string() const {
  if (dtype != DType::unicode) fail_input(origin, "expected a string, got " + descr());
  if (size() != 1) fail_input(origin, "expected one string, got shape " + shape_text());
  std::string out;
  for (std::size_t i = 0; i < item_size / 4; ++i) {
    const auto c = load_le<std::uint32_t>(&bytes[4 * i]);
    if (c == 0) break;
    append_utf8(out, c);
  }
  return out;
}

double NpyArray::as_scalar() const {
  if (size() != 1) fail_input(origin, "expected a single number, got shape " + shape_text());
  return as_float64()[0];
}

NpyArray NpyArray::from_float32(std::vector<std::size_t> s, const std::vector<float>& v) {
  return make(DType::f4, std::move(s), v);
}
NpyArray NpyArray::from_float64(std::vector<std::size_t> s, const std::vector<double>& v) {
  return make(DType::f8, std::move(s), v);
}
NpyArray NpyArray::from_int32(std::vector<std::size_t> s, const std::vector<std::int32_t>& v) {
  return make(DType::i4, std::move(s), v);
}
NpyArray NpyArray::from_int64(std::vector<std::size_t> s, const std::vector<std::int64_t>& v) {
  return make(DType::i8, std::move(s), v);
}
NpyArray NpyArray::from_uint8(std::vector<std::size_t> s, const std::vector<std::uint8_t>& v,
                              bool as_bool) {
  return make(as_bool ? DType::b1 : DType::u1, std::move(s), v);
}

NpyArray NpyArray::from_string(const std::string& utf8) {
  std::u32string cps = decode_utf8(utf8);
  if (cps.empty()) cps.push_back(0);  // numpy's '<U1' for ''
  std::vector<std::uint32_t> units(cps.begin(), cps.end());
  NpyArray a = make(DType::unicode, {}, std::vector<std::uint32_t>{0});
  a.item_size = 4 * units.size();
  a.bytes.resize(a.item_size);
  std::memcpy(a.bytes.data(), units.data(), a.item_size);
  return a;
}

NpyArray parse_npy(std::string_view b, const std::string& origin) {
  if (b.size() < kMagicLen + 4 || b.substr(0, kMagicLen) != std::string_view(kMagic, kMagicLen))
    fail_input(origin, "not a .npy array (missing the \\x93NUMPY magic)");
  const auto major = static_cast<unsigned char>(b[6]);
  if (major < 1 || major > 3)
    fail_input(origin,
               "npy format version " + std::to_string(major) + " is not supported (1, 2 or 3)");
  const auto* u = reinterpret_cast<const unsigned char*>(b.data());
  std::size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = u[8] | (u[9] << 8);
    offset = 10;
  } else {
    if (b.size() < 12) fail_input(origin, "npy header truncated");
    header_len = std::size_t(u[8]) | std::size_t(u[9]) << 8 | std::size_t(u[10]) << 16 |
                 std::size_t(u[11]) << 24;
    offset = 12;
  }
  if (header_len > kMaxNpyHeaderBytes)
    fail_input(origin, "npy header of " + std::to_string(header_len) +
                           " bytes is above the limit of " + std::to_string(kMaxNpyHeaderBytes));
  if (b.size() < offset + header_len) fail_input(origin, "npy header truncated");
  const Header h = HeaderParser(b.substr(offset, header_len), origin).parse();

  NpyArray a;
  a.origin = origin;
  parse_descr(h.descr, a, origin);
  a.shape = h.shape;
  std::size_t n = 1;
  for (auto d : a.shape) {
    if (d != 0 && n > kMaxNpyElements / d)
      fail_input(origin, "shape " + a.shape_text() + " has more than " +
                             std::to_string(kMaxNpyElements) + " elements");
    n *= d;
  }
  if (n > kMaxNpyBytes / a.item_size)  // long strings: the element cap alone would allow 256 TiB
    fail_input(origin, "array of " + a.descr() + " " + a.shape_text() + " is more than " +
                           std::to_string(kMaxNpyBytes) + " bytes");
  const std::size_t data_bytes = n * a.item_size;
  const std::size_t have = b.size() - offset - header_len;
  if (have < data_bytes)
    fail_input(origin, "truncated: shape " + a.shape_text() + " of " + a.descr() + " needs " +
                           std::to_string(data_bytes) + " data bytes, the file holds " +
                           std::to_string(have));
  if (have > data_bytes)
    fail_input(origin, std::to_string(have - data_bytes) +
                           " bytes after the array data (expected " + std::to_string(data_bytes) +
                           ")");
  const auto* data = reinterpret_cast<const std::uint8_t*>(b.data() + offset + header_len);
  a.bytes.assign(data, data + data_bytes);
  if (h.fortran && a.shape.size() > 1) a.bytes = fortran_to_c(a.bytes, a.shape, a.item_size);
  return a;
}

std::string serialize_npy(const NpyArray& a) {
  std::string dict = "{'descr': '" + a.descr() + "', 'fortran_order': False, 'shape': (";
  for (std::size_t k = 0; k < a.shape.size(); ++k)
    dict += (k ? ", " : "") + std::to_string(a.shape[k]);
  if (a.shape.size() == 1) dict += ",";
  dict += "), }";
  // Pad with spaces so the data starts at a multiple of 64 bytes, newline last (numpy's layout).
  const bool v2 = dict.size() + 1 + 10 > 65535;
  const std::size_t prefix = v2 ? 12 : 10;
  std::size_t total = prefix + dict.size() + 1;
  total = (total + 63) / 64 * 64;
  dict.append(total - prefix - dict.size() - 1, ' ');
  dict += '\n';
  std::string out(kMagic, kMagicLen);
  out += static_cast<char>(v2 ? 2 : 1);
  out += '\0';
  const std::size_t len = dict.size();
  out += static_cast<char>(len & 0xff);
  out += static_cast<char>((len >> 8) & 0xff);
  if (v2) {
    out += static_cast<char>((len >> 16) & 0xff);
    out += static_cast<char>((len >> 24) & 0xff);
  }
  out += dict;
  out.append(reinterpret_cast<const char*>(a.bytes.data()), a.bytes.size());
  return out;
}

NpyArray load_npy(const std::string& path) { return parse_npy(read_input_file(path), path); }

void save_npy(const std::string& path, const NpyArray& array) {
  write_file_atomic(path, serialize_npy(array));
}

}  // namespace sigcl::io
