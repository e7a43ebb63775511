#pragma once
// The SiGnature denoiser f(x_t, t, audio, text, g) → x0_hat on the device
// (docs/design.md#denoiser), for a batch of B windows of N frames. The step-invariant part (audio
// encoder, word embeddings, FiLM γ/β, the condition c, the global projection) is computed once per
// generation by condition(); a step then runs motion_in → FiLM + concat → token → encoder →
// motion_out.
#include <vector>

#include "host/model/weights.h"
#include "host/ops/attention.h"
#include "host/ops/row_layout.h"
#include "model_io/model.h"

namespace sigcl::model {

// What condition() leaves on the device for every step of one generation.
struct Conditioning {
  int batch = 0;          // B
  int frames = 0;         // N
  cl::Buffer gamma_beta;  // [B·N, 2·d_motion]
  cl::Buffer c;           // [B·N, d_audio + d_text]
  cl::Buffer global;      // [B, d_model]: global_proj(g)
};

// Per-(B, N) scratch reused by every step.
struct Workspace {
  int batch = 0, frames = 0;
  cl::Buffer h;     // [B·N, d_motion]
  cl::Buffer seq;   // [B·(N+1), d_model]
  cl::Buffer qkv;   // [B·(N+1), 3·d_model]
  cl::Buffer attn;  // [B·(N+1), d_model]
  cl::Buffer sum;   // [B·(N+1), d_model]: pre-LayerNorm residual sums
  // With the LayerNorms folded (DeviceWeights::layernorms_folded): the row statistics of sum
  // and of seq, which then holds the second residual sum of each layer.
  cl::Buffer sum_stats, seq_stats;
  cl::Buffer ff;  // [B·(N+1), d_ff], rows ff_ld apart (ops::gemm_x_ld: FF2 reads it as X)
  int ff_ld = 0;
  cl::Buffer x0;  // [B·(N+1), C]: the prediction, token rows included (layout x0_layout())
  ops::RowLayout x0_layout() const { return ops::RowLayout::with_token(frames); }
};

// time_embed(pe[t]) for a list of timesteps, [count, d_model] on the device.
struct TimestepEmbeddings {
  int count = 0;
  cl::Buffer rows;
};

class Denoiser {
 public:
  Denoiser(cl::Context& ctx, const model_io::Model& model);

  const model_io::Config& config() const { return config_; }
  const DeviceWeights& weights() const { return weights_; }
  cl::Context& context() const { return ctx_; }

  // audio [B, N·S] f32 at the model's rate, tokens [B, N] int32, global [B, d_global] f32.
  Conditioning condition(const cl::Buffer& audio, const cl::Buffer& tokens,
                         const cl::Buffer& global, int B, int N) const;
  // The timestep token embeddings for `timesteps` (each in [0, T)), computed once.
  TimestepEmbeddings embed_timesteps(const std::vector<int>& timesteps) const;
  Workspace workspace(int B, int N) const;

  // One denoiser call on x_t [B, N, C] (plain rows). Window b uses timestep embedding row
  // `temb_row + b·temb_stride` (stride 0: one timestep for the batch, as in sampling). The
  // prediction lands in ws.x0 with layout ws.x0_layout().
  void predict(const Conditioning& cond, const cl::Buffer& x_t, const TimestepEmbeddings& temb,
               int temb_row, int temb_stride, Workspace& ws) const;

 private:
  cl::Context& ctx_;
  // The encoder layers and motion_out of predict(): with LayerNorm kernels, or folded.
  void encoder(int M, const ops::AttentionArgs& attn, Workspace& ws) const;
  void encoder_folded(int M, const ops::AttentionArgs& attn, Workspace& ws) const;

  model_io::Config config_;
  DeviceWeights weights_;
};

}  // namespace sigcl::model
