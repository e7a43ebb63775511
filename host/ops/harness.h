#pragma once
// The ops harness (in the spirit of ggml's test-backend-ops): one table of ops × shapes. `test`
// checks each op against a host reference with the op's stated tolerance; `perf` times it after
// a warm-up and relates it to the device's peak measured in the same run.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "host/runtime/context.h"

namespace sigcl::ops {

struct OpCheck {
  double error = 0;      // the op's error metric (see `metric`)
  double tolerance = 0;  // stated per op
  std::string metric;    // e.g. "max|d|/max|ref|"
  bool passed() const { return error <= tolerance; }
};

struct OpCase {
  std::string op;     // op name, as `--op` selects it
  std::string shape;  // human-readable shape, e.g. "m=197 n=512 k=512 gelu"
  std::map<std::string, long> dims;  // machine-readable shape for JSON (m, n, k, …)
  // Runs the op and its reference on fresh inputs and compares them.
  std::function<OpCheck(cl::Context&)> test;
  // Sets up inputs once and returns a closure that enqueues one run. Empty: test-only case.
  std::function<std::function<void()>(cl::Context&)> perf;
  double flops = 0;  // per run (0 for memory-bound ops)
  double bytes = 0;  // minimal global-memory traffic per run
  // Cases of an op's tuned choice: the variant the tuner picks on this device (perf shows it).
  std::function<std::string(cl::Context&)> tuned_choice;
};

// Every case of every op, in a stable order. Each op contributes its own list (cases_*.cpp).
std::vector<OpCase> all_cases();
std::vector<OpCase> normalize_cases();
// The non-GEMM model and sampler ops (cases_layernorm.cpp … cases_jmi.cpp).
std::vector<OpCase> layernorm_cases();
std::vector<OpCase> activation_cases();
std::vector<OpCase> film_cases();
std::vector<OpCase> token_row_cases();
std::vector<OpCase> embedding_cases();
std::vector<OpCase> gather_rows_cases();
std::vector<OpCase> slices_cases();
std::vector<OpCase> conv1d_cases();
std::vector<OpCase> noise_cases();
std::vector<OpCase> ddim_cases();
std::vector<OpCase> handshake_cases();
std::vector<OpCase> jmi_cases();
std::vector<OpCase> gemm_cases();
std::vector<OpCase> attention_cases();

// Distinct op names in all_cases(), in order of first appearance.
std::vector<std::string> op_names(const std::vector<OpCase>& cases);

// max|got − ref| / max(max|ref|, floor): a scale-free error for ops whose outputs vary in size.
double relative_max_error(const std::vector<float>& got, const std::vector<float>& ref,
                          double floor = 1e-30);
double max_abs_error(const std::vector<float>& got, const std::vector<float>& ref);

// Deterministic inputs for cases: n floats uniform in [lo, hi) from `seed`.
std::vector<float> random_floats(std::size_t n, unsigned seed, float lo = -1.0f, float hi = 1.0f);

struct Peak {
  double gflops = 0;  // fp32 FMA throughput
  double gbps = 0;    // copy bandwidth (bytes read + written per second)
};
Peak measure_peak(cl::Context& ctx);

// Median seconds of the peak copy kernel moving `bytes` in total (bytes/2 read, bytes/2
// written): what a memory-bound op's own footprint gets from caches and DRAM at that moment.
// On a shared machine it is the steadier yardstick, timed next to the op.
double time_copy_of(cl::Context& ctx, double bytes, double min_total_seconds = 0.3);

struct PerfSample {
  double median_seconds = 0;
  double min_seconds = 0;
  double max_seconds = 0;
  int repeats = 0;
};
// Warms up, then repeats `run` + clFinish until `min_total_seconds` have passed (at least
// `min_repeats` times), and returns the spread of wall times per run.
PerfSample time_runs(cl::Context& ctx, const std::function<void()>& run,
                     double min_total_seconds = 0.3, int min_repeats = 5);

}  // namespace sigcl::ops
