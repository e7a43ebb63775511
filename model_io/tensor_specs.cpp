#include "model_io/tensor_specs.h"

namespace sigcl::model_io {
namespace {

void linear(std::vector<TensorSpec>& out, const std::string& name, std::int64_t in,
            std::int64_t n) {
  out.push_back({name + ".weight", {n, in}});
  out.push_back({name + ".bias", {n}});
}

}  // namespace

std::string audio_conv_weight_name(std::size_t index) {
  return "audio_enc." + std::to_string(2 * index) + ".weight";
}
std::string audio_conv_bias_name(std::size_t index) {
  return "audio_enc." + std::to_string(2 * index) + ".bias";
}

std::vector<TensorSpec> expected_tensors(const Config& c) {
  const std::int64_t C = c.feature_dim, d = c.d_model;
  std::vector<TensorSpec> t;
  linear(t, "motion_in", C, c.d_motion);
  std::int64_t in_channels = 1;
  for (std::size_t i = 0; i < c.audio_convs.size(); ++i) {
    const auto& conv = c.audio_convs[i];
    t.push_back({audio_conv_weight_name(i), {conv.out_channels, in_channels, conv.kernel}});
    t.push_back({audio_conv_bias_name(i), {conv.out_channels}});
    in_channels = conv.out_channels;
  }
  t.push_back({"text_emb.weight", {c.vocab_size, c.d_text}});
  linear(t, "film.0", c.d_cond(), d);
  linear(t, "film.2", d, 2 * c.d_motion);
  linear(t, "time_embed.0", d, d);
  linear(t, "time_embed.2", d, d);
  linear(t, "global_proj", c.d_global, d);
  for (int l = 0; l < c.n_layers; ++l) {
    const std::string p = "encoder.layers." + std::to_string(l) + ".";
    t.push_back({p + "self_attn.in_proj_weight", {3 * d, d}});
    t.push_back({p + "self_attn.in_proj_bias", {3 * d}});
    linear(t, p + "self_attn.out_proj", d, d);
    linear(t, p + "linear1", d, c.d_ff);
    linear(t, p + "linear2", c.d_ff, d);
    for (const char* norm : {"norm1", "norm2"}) {
      t.push_back({p + norm + ".weight", {d}});
      t.push_back({p + norm + ".bias", {d}});
    }
  }
  linear(t, "motion_out", d, C);
  t.push_back({"pe", {c.pe_rows, d}, false});
  t.push_back({"motion_mean", {C}, false});
  t.push_back({"motion_std", {C}, false});
  return t;
}

}  // namespace sigcl::model_io
