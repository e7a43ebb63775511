#include "host/ops/variant_tuning.h"

#include <cmath>
#include <map>
#include <mutex>

#include "host/ops/tuning_cache.h"
#include "host/runtime/timing.h"

namespace sigcl::ops {

double time_variant(cl::Context& ctx, const VariantCandidate& c, double best_so_far) {
  cl::TimingLimits limits;
  limits.min_total_seconds = 0;
  limits.min_repeats = limits.max_repeats = 3;
  limits.give_up_above = 3 * best_so_far;
  return cl::time_runs(ctx, c.run, limits, c.warm_up ? c.warm_up : std::function<void()>([] {}))
      .median_seconds;
}

int tune_variant(cl::Context& ctx, const std::string& key,
                 const std::vector<VariantCandidate>& candidates, TuningCache* cache) {
  TuningCache& c = cache ? *cache : TuningCache::shared();
  const std::string device = ctx.device().cache_key();
  if (auto e = c.get(device, key); e && e->is_object() && (*e)["variant"].is_string()) {
    const std::string name = (*e)["variant"];
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if (candidates[i].name == name) return int(i);
    // A name this build does not offer (here) is measured again and replaced.
  }
  nlohmann::json seconds = nlohmann::json::object();
  int best = 0;
  double best_s = INFINITY;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const double s = time_variant(ctx, candidates[i], best_s);
    seconds[candidates[i].name] = s;
    if (s < best_s) {
      best_s = s;
      best = int(i);
    }
  }
  c.put(device, key, {{"variant", candidates[best].name}, {"seconds", seconds}});
  return best;
}

int tuned_variant_memo(cl::Context& ctx, const std::string& key,
                       const std::function<std::vector<VariantCandidate>()>& make) {
  static std::mutex mutex;
  static std::map<std::string, int> memo;
  const std::string id = ctx.device().cache_key() + "\n" + key;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = memo.find(id); it != memo.end()) return it->second;
  }
  const int choice = tune_variant(ctx, key, make());
  std::lock_guard<std::mutex> lock(mutex);
  memo[id] = choice;
  return choice;
}

}  // namespace sigcl::ops
