#include "host/model/denoiser.h"

#include <string>

#include "host/common/error.h"
#include "host/ops/activation.h"
#include "host/ops/attention.h"
#include "host/ops/conv1d.h"
#include "host/ops/embedding.h"
#include "host/ops/film.h"
#include "host/ops/layernorm.h"

namespace sigcl::model {
namespace {

cl::Buffer floats(cl::Context& ctx, std::size_t n) { return ctx.alloc(n * sizeof(float)); }

ops::LinearArgs dense(int M, const cl::Buffer& x, const cl::Buffer& y,
                      ops::Activation act = ops::Activation::none) {
  return ops::LinearArgs::dense(M, x, y, act);
}

// The LayerNorms fold into the GEMMs where every encoder GEMM can be the cpu variant: on CPU
// devices, unless SIGCL_GEMM_VARIANT forces another.
bool fold_layernorms(const cl::Context& ctx, const model_io::Config& cfg) {
  const auto forced = ops::forced_variant_from_env();
  return ctx.device().is_cpu() && cfg.n_layers > 0 && (!forced || *forced == ops::GemmVariant::cpu);
}

}  // namespace

Denoiser::Denoiser(cl::Context& ctx, const model_io::Model& model)
    : ctx_(ctx),
      config_(model.config),
      weights_(upload_weights(ctx, model, fold_layernorms(ctx, model.config))) {
  // Attention and LayerNorm choose their kernel variant by measurement; doing it at load keeps
  // the measurement (and its buffers) out of the first batch.
  const int D = config_.d_model;
  ops::pretune_attention(ctx, config_.window + 1, config_.n_heads, D / config_.n_heads);
  ops::pretune_layernorm(ctx, D, false);
}

Conditioning Denoiser::condition(const cl::Buffer& audio, const cl::Buffer& tokens,
                                 const cl::Buffer& global, int B, int N) const {
  const auto& cfg = config_;
  const int rows = B * N, dc = cfg.d_cond();
  Conditioning cond;
  cond.batch = B;
  cond.frames = N;
  cond.c = floats(ctx_, std::size_t(rows) * dc);

  // Audio encoder: channels-first convs over the waveform; the last writes a = c[:, 0:d_audio]
  // time-major, so c = [a; s] is assembled in place.
  cl::Buffer x;
  const cl::Buffer* in = &audio;
  int channels = 1, length = N * cfg.samples_per_frame;
  for (std::size_t i = 0; i < weights_.audio_convs.size(); ++i) {
    const auto& conv = weights_.audio_convs[i];
    ops::Conv1dShape shape;
    shape.batch = B;
    shape.in_channels = channels;
    shape.in_length = length;
    shape.out_channels = conv.spec.out_channels;
    shape.kernel = conv.spec.kernel;
    shape.stride = conv.spec.stride;
    shape.padding = conv.spec.pad;
    const int out_length = shape.out_length();
    const bool last = i + 1 == weights_.audio_convs.size();
    if (last) {
      if (out_length != N)
        throw RuntimeError("the audio encoder maps " + std::to_string(N) + " frames of audio to " +
                           std::to_string(out_length) + " frames");
      ops::conv1d(ctx_, *in, conv.weight, conv.bias, cond.c, shape, conv.spec.silu_after,
                  ops::ConvLayout::TimeMajor, 0, dc);
    } else {
      cl::Buffer y = floats(ctx_, std::size_t(B) * shape.out_channels * out_length);
      ops::conv1d(ctx_, *in, conv.weight, conv.bias, y, shape, conv.spec.silu_after);
      x = std::move(y);
      in = &x;
    }
    channels = shape.out_channels;
    length = out_length;
  }
  // s = text_emb(tokens) into c[:, d_audio:].
  ops::embedding(ctx_, weights_.text_emb, cfg.vocab_size, cfg.d_text, tokens, rows, cond.c,
                 cfg.d_audio, dc);

  // FiLM: gamma, beta = film(c) — Linear · SiLU · Linear.
  cl::Buffer hidden = floats(ctx_, std::size_t(rows) * cfg.d_model);
  cond.gamma_beta = floats(ctx_, std::size_t(rows) * 2 * cfg.d_motion);
  ops::linear(ctx_, weights_.film_in, dense(rows, cond.c, hidden, ops::Activation::silu));
  ops::linear(ctx_, weights_.film_out, dense(rows, hidden, cond.gamma_beta));

  cond.global = floats(ctx_, std::size_t(B) * cfg.d_model);
  ops::linear(ctx_, weights_.global_proj, dense(B, global, cond.global));
  return cond;
}

TimestepEmbeddings Denoiser::embed_timesteps(const std::vector<int>& timesteps) const {
  const int n = static_cast<int>(timesteps.size()), D = config_.d_model;
  for (int t : timesteps)
    if (t < 0 || t >= config_.diffusion_steps || t >= config_.pe_rows)
      throw InputError("timestep " + std::to_string(t) + " is outside [0, " +
                       std::to_string(config_.diffusion_steps) + ")");
  TimestepEmbeddings e;
  e.count = n;
  e.rows = floats(ctx_, std::size_t(n) * D);
  cl::Buffer ids = ctx_.upload(timesteps);
  cl::Buffer pe_t = floats(ctx_, std::size_t(n) * D), hidden = floats(ctx_, std::size_t(n) * D);
  ops::gather_rows(ctx_, weights_.pe, config_.pe_rows, D, ids, 0, n, pe_t);
  ops::linear(ctx_, weights_.time_in, dense(n, pe_t, hidden, ops::Activation::silu));
  ops::linear(ctx_, weights_.time_out, dense(n, hidden, e.rows));
  return e;
}

Workspace Denoiser::workspace(int B, int N) const {
  const auto& cfg = config_;
  const std::size_t rows = std::size_t(B) * (N + 1);
  Workspace ws;
  ws.batch = B;
  ws.frames = N;
  ws.h = floats(ctx_, std::size_t(B) * N * cfg.d_motion);
  ws.seq = floats(ctx_, rows * cfg.d_model);
  ws.qkv = floats(ctx_, rows * 3 * cfg.d_model);
  ws.attn = floats(ctx_, rows * cfg.d_model);
  ws.sum = floats(ctx_, rows * cfg.d_model);
  ws.ff_ld = ops::gemm_x_ld(cfg.d_ff);
  ws.ff = floats(ctx_, rows * ws.ff_ld);
  ws.x0 = floats(ctx_, rows * cfg.feature_dim);
  if (weights_.layernorms_folded) {
    const std::size_t stats =
        ops::gemm_stats_floats(int(rows), cfg.d_model, ops::cpu_panel_width(ctx_.device()));
    ws.sum_stats = floats(ctx_, stats);
    ws.seq_stats = floats(ctx_, stats);
  }
  return ws;
}

void Denoiser::predict(const Conditioning& cond, const cl::Buffer& x_t,
                       const TimestepEmbeddings& temb, int temb_row, int temb_stride,
                       Workspace& ws) const {
  const auto& cfg = config_;
  const int B = cond.batch, N = cond.frames, D = cfg.d_model;
  const int M = B * (N + 1);
  if (ws.batch != B || ws.frames != N)
    throw RuntimeError("denoiser workspace is sized for another batch");
  if (temb_row < 0 || temb_row + (temb_stride ? B : 1) > temb.count)
    throw RuntimeError("timestep embedding row " + std::to_string(temb_row) + " out of range");

  ops::linear(ctx_, weights_.motion_in, dense(B * N, x_t, ws.h));
  ops::film_concat(ctx_, ws.h, cond.gamma_beta, cond.c, weights_.pe, ws.seq, B, N, cfg.d_motion,
                   cfg.d_cond());
  ops::token_row(ctx_, temb.rows, temb_row, temb_stride, cond.global, weights_.pe, ws.seq, B, N, D);

  ops::AttentionArgs attn;
  attn.windows = B;
  attn.tokens = N + 1;
  attn.heads = cfg.n_heads;
  attn.head_dim = D / cfg.n_heads;
  attn.qkv.buffer = &ws.qkv;
  attn.out.buffer = &ws.attn;
  if (weights_.layernorms_folded)
    encoder_folded(M, attn, ws);
  else
    encoder(M, attn, ws);
}

// The encoder (post-LN, torch TransformerEncoderLayer with norm_first = False:
// x = norm1(x + SA(x)); x = norm2(x + FF(x))) and motion_out, with LayerNorm kernels; the
// residuals are fused into the GEMMs. motion_out runs over every row; the token rows are skipped
// by readers through x0_layout().
void Denoiser::encoder(int M, const ops::AttentionArgs& attn, Workspace& ws) const {
  const auto& cfg = config_;
  const int D = cfg.d_model;
  for (const auto& layer : weights_.layers) {
    ops::linear(ctx_, layer.in_proj, dense(M, ws.seq, ws.qkv));
    ops::attention(ctx_, attn);
    ops::LinearArgs out_proj = dense(M, ws.attn, ws.sum);
    out_proj.residual.buffer = &ws.seq;
    ops::linear(ctx_, layer.out_proj, out_proj);
    ops::layernorm(ctx_, ws.sum, layer.norm1_weight, layer.norm1_bias, ws.seq, M, D,
                   cfg.layer_norm_eps);
    ops::LinearArgs ff_in = dense(M, ws.seq, ws.ff, ops::Activation::gelu);
    ff_in.y.ld = ws.ff_ld;
    ops::linear(ctx_, layer.linear1, ff_in);
    ops::LinearArgs ff_out = dense(M, ws.ff, ws.sum);
    ff_out.x.ld = ws.ff_ld;
    ff_out.residual.buffer = &ws.seq;
    ops::linear(ctx_, layer.linear2, ff_out);
    ops::layernorm(ctx_, ws.sum, layer.norm2_weight, layer.norm2_bias, ws.seq, M, D,
                   cfg.layer_norm_eps);
  }
  ops::linear(ctx_, weights_.motion_out, dense(M, ws.seq, ws.x0));
}

// The encoder and motion_out with the LayerNorms folded into the GEMMs (weights.h): the residual
// sums alternate between ws.sum (out-projection: x + SA(x)) and ws.seq (FF2: x + FF(x)), each
// written with its row statistics, and the GEMMs that read a LayerNorm of either (as X or as
// the residual) apply it from those statistics. Layer 0 reads ws.seq as the film/token rows.
void Denoiser::encoder_folded(int M, const ops::AttentionArgs& attn, Workspace& ws) const {
  const float eps = config_.layer_norm_eps;
  const ops::LayerNormInput none;
  for (std::size_t l = 0; l < weights_.layers.size(); ++l) {
    const auto& layer = weights_.layers[l];
    const EncoderLayerWeights* prev = l ? &weights_.layers[l - 1] : nullptr;
    // norm2 of the layer before (identity for layer 0) on ws.seq.
    const ops::LayerNormInput seq_x =
        prev ? ops::LayerNormInput{&ws.seq_stats, nullptr, nullptr, eps} : none;
    const ops::LayerNormInput seq_r =
        prev ? ops::LayerNormInput{&ws.seq_stats, &prev->norm2_weight, &prev->norm2_bias, eps}
             : none;
    ops::LinearArgs qkv = dense(M, ws.seq, ws.qkv);
    qkv.x_ln = seq_x;
    ops::linear(ctx_, layer.in_proj, qkv);
    ops::attention(ctx_, attn);
    ops::LinearArgs out_proj = dense(M, ws.attn, ws.sum);
    out_proj.residual.buffer = &ws.seq;
    out_proj.residual_ln = seq_r;
    out_proj.stats_out = &ws.sum_stats;
    ops::linear(ctx_, layer.out_proj, out_proj);
    ops::LinearArgs ff_in = dense(M, ws.sum, ws.ff, ops::Activation::gelu);
    ff_in.x_ln = {&ws.sum_stats, nullptr, nullptr, eps};
    ff_in.y.ld = ws.ff_ld;
    ops::linear(ctx_, layer.linear1, ff_in);
    ops::LinearArgs ff_out = dense(M, ws.ff, ws.seq);
    ff_out.x.ld = ws.ff_ld;
    ff_out.residual.buffer = &ws.sum;
    ff_out.residual_ln = {&ws.sum_stats, &layer.norm1_weight, &layer.norm1_bias, eps};
    ff_out.stats_out = &ws.seq_stats;
    ops::linear(ctx_, layer.linear2, ff_out);
  }
  ops::LinearArgs out = dense(M, ws.seq, ws.x0);
  out.x_ln = {&ws.seq_stats, nullptr, nullptr, eps};
  ops::linear(ctx_, weights_.motion_out, out);
}
}  // namespace sigcl::model
