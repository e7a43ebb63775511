#include "host/io/embedding.h"

#include <cmath>

#include "host/io/input_file.h"
#include "host/io/npy.h"

namespace sigcl::io {

std::vector<float> parse_global_embedding(std::string_view bytes, const std::string& origin,
                                          std::size_t d_global) {
  const NpyArray a = parse_npy(bytes, origin);
  const bool vector_shape = a.shape.size() == 1 || (a.shape.size() == 2 && a.shape[0] == 1);
  if (!vector_shape || a.shape.back() != d_global)
    fail_input(origin, "expected a global embedding of shape [" + std::to_string(d_global) +
                           "] (d_global), got " + a.shape_text());
  if (a.dtype != DType::f4 && a.dtype != DType::f8)
    fail_input(origin, "expected float32 or float64 values, got " + a.descr());
  std::vector<float> v = a.as_float32();
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      fail_input(origin,
                 "value " + std::to_string(i) + " is " + number_text(v[i]) + ", expected finite");
  return v;
}

std::vector<float> load_global_embedding(const std::string& path, std::size_t d_global) {
  // A header and d_global doubles at most; a stray path to something big is refused unread.
  return parse_global_embedding(read_input_file(path, kMaxNpyHeaderBytes + 12 + d_global * 8), path,
                                d_global);
}

}  // namespace sigcl::io
