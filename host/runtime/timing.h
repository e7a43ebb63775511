#pragma once
// Wall-clock timing of device work: the one loop that `sigcl ops perf`, the peak probes and the
// GEMM tuning all use (run, clFinish, repeat; report the spread).
#include <functional>
#include <limits>

#include "host/runtime/context.h"

namespace sigcl::cl {

struct PerfSample {
  double median_seconds = 0;
  double min_seconds = 0;
  double max_seconds = 0;
  int repeats = 0;
};

struct TimingLimits {
  double min_total_seconds = 0.3;  // keep repeating until this much time has been measured ...
  int min_repeats = 5;             // ... and at least this many runs
  int max_repeats = 10000;
  // Stop after a run slower than this: the caller only needs to know it lost (GEMM tuning).
  double give_up_above = std::numeric_limits<double>::infinity();
};

// Runs `warm_up` (default: `run` once; first launches compile kernels and touch memory), then
// repeats `run` + clFinish within `limits`, and returns the spread of wall times per run.
PerfSample time_runs(Context& ctx, const std::function<void()>& run, const TimingLimits& limits,
                     const std::function<void()>& warm_up = {});

// The common form: at least `min_repeats` runs and `min_total_seconds` of them.
PerfSample time_runs(Context& ctx, const std::function<void()>& run, double min_total_seconds = 0.3,
                     int min_repeats = 5);

}  // namespace sigcl::cl
