#include "host/runtime/timing.h"

#include <algorithm>
#include <chrono>
#include <vector>

namespace sigcl::cl {

PerfSample time_runs(Context& ctx, const std::function<void()>& run, const TimingLimits& limits,
                     const std::function<void()>& warm_up) {
  using clock = std::chrono::steady_clock;
  (warm_up ? warm_up : run)();
  ctx.finish();
  std::vector<double> times;
  double total = 0;
  while (static_cast<int>(times.size()) < limits.min_repeats || total < limits.min_total_seconds) {
    const auto t0 = clock::now();
    run();
    ctx.finish();
    const double s = std::chrono::duration<double>(clock::now() - t0).count();
    times.push_back(s);
    total += s;
    if (static_cast<int>(times.size()) >= limits.max_repeats || s > limits.give_up_above) break;
  }
  std::sort(times.begin(), times.end());
  PerfSample p;
  p.repeats = static_cast<int>(times.size());
  p.min_seconds = times.front();
  p.max_seconds = times.back();
  const std::size_t n = times.size();
  p.median_seconds = n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
  return p;
}

PerfSample time_runs(Context& ctx, const std::function<void()>& run, double min_total_seconds,
                     int min_repeats) {
  TimingLimits limits;
  limits.min_total_seconds = min_total_seconds;
  limits.min_repeats = min_repeats;
  return time_runs(ctx, run, limits);
}

}  // namespace sigcl::cl
