#include "host/ops/gemm_tuning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "host/common/random_floats.h"
#include "host/ops/gemm_launch.h"
#include "host/ops/tuning_cache.h"
#include "host/runtime/timing.h"

namespace sigcl::ops::detail {
namespace {

// The candidate likely to win goes first, so the others can be abandoned after one slow run.
std::vector<GemmVariant> candidates(const cl::DeviceInfo& device) {
  std::vector<GemmVariant> order =
      device.is_cpu()
          ? std::vector<GemmVariant>{GemmVariant::cpu, GemmVariant::clblast, GemmVariant::tiled}
          : std::vector<GemmVariant>{GemmVariant::clblast, GemmVariant::tiled, GemmVariant::cpu};
  order.erase(std::remove_if(order.begin(), order.end(),
                             [&](GemmVariant v) { return !gemm_variant_supported(device, v); }),
              order.end());
  return order;
}

// Median of up to three timed runs. The warm-up (which compiles) runs on one row, and a
// candidate whose timed run is over 3× the best so far stops there: it has lost. On PoCL the
// GPU candidates are 10–25× slower, so this keeps the first-run cost near one run of each.
double time_candidate(cl::Context& ctx, GemmVariant v, const PackedLinear& layer,
                      const LinearArgs& args, double best_so_far) {
  LinearArgs one = args;
  one.M = 1;
  cl::TimingLimits limits;
  limits.min_total_seconds = 0;
  limits.min_repeats = limits.max_repeats = 3;
  limits.give_up_above = 3 * best_so_far;
  return cl::time_runs(
             ctx, [&] { linear_with(ctx, v, layer, args); }, limits,
             [&] { linear_with(ctx, v, layer, one); })
      .median_seconds;
}

nlohmann::json measure(cl::Context& ctx, const PackedLinear& layer, int bucket) {
  const int M = gemm_bucket_representative(bucket);
  cl::Buffer x = ctx.upload(random_floats(std::size_t(M) * layer.K, 7));
  cl::Buffer y = ctx.alloc(std::size_t(M) * layer.N * sizeof(float));
  const LinearArgs args = LinearArgs::dense(M, x, y);
  nlohmann::json seconds = nlohmann::json::object();
  GemmVariant best = GemmVariant::cpu;
  double best_s = INFINITY;
  for (GemmVariant v : candidates(ctx.device())) {
    const double s = time_candidate(ctx, v, layer, args, best_s);
    seconds[variant_name(v)] = s;
    if (s < best_s) {
      best_s = s;
      best = v;
    }
  }
  return {{"variant", variant_name(best)}, {"m", M}, {"seconds", seconds}};
}

}  // namespace

std::string gemm_tuning_key(int N, int K, int bucket) {
  return std::string(kGemmTuningVersion) + " n=" + std::to_string(N) + " k=" + std::to_string(K) +
         " " + gemm_bucket_name(bucket);
}

std::array<GemmVariant, kGemmBuckets> tune_linear(cl::Context& ctx, const PackedLinear& layer,
                                                  TuningCache* cache) {
  TuningCache& c = cache ? *cache : TuningCache::shared();
  const std::string device = ctx.device().cache_key();
  std::array<GemmVariant, kGemmBuckets> choice{};
  for (int b = 0; b < kGemmBuckets; ++b) {
    const std::string key = gemm_tuning_key(layer.N, layer.K, b);
    if (auto e = c.get(device, key); e && e->is_object() && (*e)["variant"].is_string()) {
      try {
        const GemmVariant v = parse_variant((*e)["variant"], "tuning cache entry " + key);
        if (gemm_variant_supported(ctx.device(), v)) {
          choice[b] = v;
          continue;
        }
      } catch (const std::exception&) {
        // An entry this build does not understand is measured again and replaced.
      }
    }
    const nlohmann::json entry = measure(ctx, layer, b);
    c.put(device, key, entry);
    choice[b] = parse_variant(entry["variant"], key);
  }
  return choice;
}

}  // namespace sigcl::ops::detail
