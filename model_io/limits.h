#pragma once
// Bounds on what load_model accepts, checked before anything is allocated.
#include <cstdint>

namespace sigcl::model_io {

// protobuf cannot parse a message over 2 GiB; bigger weights must be stored as external data.
constexpr std::uint64_t kMaxModelFileBytes = 2147483647ull;
// All tensor bytes together (in the file or external), what the engine is willing to hold.
constexpr std::uint64_t kMaxTotalTensorBytes = 8ull << 30;
constexpr std::int64_t kMaxTensorElements = std::int64_t{1} << 30;
constexpr int kMaxTensorRank = 8;
// Any width, length or count in the metadata; keeps every derived shape inside int arithmetic.
constexpr int kMaxHyperParameter = 1 << 20;
// Counts that multiply the tensors a file must name (16 per layer, 2 per conv): the list of
// expected tensors is built before any is read, so these keep a tiny file from making it huge.
constexpr int kMaxLayers = 1024;
constexpr int kMaxAudioConvs = 64;
// Tensors start on this boundary so kernels and SIMD code may assume it.
constexpr std::size_t kTensorAlignment = 64;

}  // namespace sigcl::model_io
