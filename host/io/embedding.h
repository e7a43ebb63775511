#pragma once
// The optional global sentence embedding (CLIP text, d_global values) a user hands in as .npy.
#include <string>
#include <string_view>
#include <vector>

namespace sigcl::io {

// A float .npy of shape [d_global] or [1, d_global]; any other length, or a NaN/inf, is an
// InputError naming the file.
std::vector<float> parse_global_embedding(std::string_view bytes, const std::string& origin,
                                          std::size_t d_global);
std::vector<float> load_global_embedding(const std::string& path, std::size_t d_global);

}  // namespace sigcl::io
