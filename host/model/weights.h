#pragma once
// The denoiser's weights on the device: uploaded once per model and context, linear layers
// packed for the GEMM variant tuned for this device (host/ops/gemm.h).
#include <vector>

#include "host/ops/gemm.h"
#include "model_io/model.h"

namespace sigcl::model {

struct EncoderLayerWeights {
  ops::PackedLinear in_proj, out_proj, linear1, linear2;
  cl::Buffer norm1_weight, norm1_bias, norm2_weight, norm2_bias;
};

struct ConvWeights {
  model_io::ConvLayer spec;  // kernel, stride, pad, channels, SiLU after
  cl::Buffer weight, bias;
};

struct DeviceWeights {
  ops::PackedLinear motion_in, film_in, film_out, time_in, time_out, global_proj, motion_out;
  std::vector<EncoderLayerWeights> layers;
  std::vector<ConvWeights> audio_convs;
  cl::Buffer text_emb;                 // [vocab, d_text]
  cl::Buffer pe;                       // [pe_rows, d_model]
  cl::Buffer motion_mean, motion_std;  // [C]
};

DeviceWeights upload_weights(cl::Context& ctx, const model_io::Model& model);

}  // namespace sigcl::model
