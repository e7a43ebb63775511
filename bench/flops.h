#pragma once
// Floating-point work of the SiGnature denoiser, counted from its config (docs/bench.md):
// every linear layer (2·rows·in·out) and attention's Q·Kᵀ and P·V (2·T²·d_model each per
// window). Biases, LayerNorm, softmax, activations, the audio convolutions and the sampler's
// element-wise ops are not counted: they are a few percent of the work.
#include "model_io/config.h"

namespace sigcl::bench {

struct StepFlops {
  double linear = 0;     // motion_in, per layer in_proj/out_proj/linear1/linear2, motion_out
  double attention = 0;  // Q·Kᵀ and P·V over N+1 tokens
  double total() const { return linear + attention; }
};

// One denoiser call on B windows of N frames (N + 1 tokens with the global token).
StepFlops step_flops(const model_io::Config& cfg, int B, int N);

// Once per generation of K steps: FiLM (two linears over B·N rows), the global projection
// (B rows) and the K timestep embeddings (two d_model × d_model linears per row).
double generation_setup_flops(const model_io::Config& cfg, int B, int N, int K);

// A whole K-step generation: K denoiser calls plus the setup above.
struct GenerationFlops {
  double linear = 0, attention = 0;
  double total() const { return linear + attention; }
};
GenerationFlops generation_flops(const model_io::Config& cfg, int B, int N, int K);

}  // namespace sigcl::bench
