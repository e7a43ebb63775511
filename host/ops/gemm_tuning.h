#pragma once
// Choosing a GEMM candidate per M bucket: the tuning cache, else a measurement.
#include <array>
#include <string>

#include "host/ops/gemm.h"

namespace sigcl::ops::detail {

// Bump when a kernel changes enough to invalidate earlier decisions.
constexpr const char* kGemmTuningVersion = "gemm.v1";

// The cache key of one shape class, e.g. "gemm.v1 n=1536 k=512 m>512".
std::string gemm_tuning_key(int N, int K, int bucket);

// `layer` holds every layout. Returns the winner per bucket, measuring cache misses only.
std::array<GemmVariant, kGemmBuckets> tune_linear(cl::Context& ctx, const PackedLinear& layer,
                                                  TuningCache* cache);

}  // namespace sigcl::ops::detail
