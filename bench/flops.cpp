#include "bench/flops.h"

namespace sigcl::bench {
namespace {

double linear(double rows, double in, double out) { return 2.0 * rows * in * out; }

}  // namespace

StepFlops step_flops(const model_io::Config& cfg, int B, int N) {
  const double D = cfg.d_model, C = cfg.feature_dim, frames = double(B) * N;
  const double tokens = N + 1.0, rows = B * tokens;
  StepFlops f;
  f.linear = linear(frames, C, cfg.d_motion) + linear(frames, D, C);
  const double per_layer = linear(rows, D, 3 * D) + linear(rows, D, D) + linear(rows, D, cfg.d_ff) +
                           linear(rows, cfg.d_ff, D);
  f.linear += cfg.n_layers * per_layer;
  // Per head: 2·T²·head_dim for Q·Kᵀ and as much for P·V; summed over heads, 4·T²·D.
  f.attention = cfg.n_layers * B * 4.0 * tokens * tokens * D;
  return f;
}

double generation_setup_flops(const model_io::Config& cfg, int B, int N, int K) {
  const double D = cfg.d_model, frames = double(B) * N;
  return linear(frames, cfg.d_cond(), D) + linear(frames, D, 2.0 * cfg.d_motion) +
         linear(B, cfg.d_global, D) + 2 * linear(K, D, D);
}

GenerationFlops generation_flops(const model_io::Config& cfg, int B, int N, int K) {
  const StepFlops step = step_flops(cfg, B, N);
  GenerationFlops g;
  g.linear = K * step.linear + generation_setup_flops(cfg, B, N, K);
  g.attention = K * step.attention;
  return g;
}

}  // namespace sigcl::bench
