#pragma once
// One denoiser call on the five named inputs of the ONNX contract (docs/design.md#onnx), so any
// runtime can be checked against sigcl: `sigcl forward` and the golden tests use it.
#include <cstdint>
#include <vector>

#include "host/io/npz.h"
#include "host/model/denoiser.h"

namespace sigcl::model {

struct ForwardInputs {
  int batch = 0, frames = 0;              // B, N
  std::vector<float> x_t;                 // [B, N, C]
  std::vector<std::int32_t> timestep;     // [B], each in [0, T)
  std::vector<float> audio;               // [B, N·S]
  std::vector<std::int32_t> text_tokens;  // [B, N], each in [0, vocab)
  std::vector<float> global_embedding;    // [B, d_global]
};

// Reads `x_t`, `timestep`, `audio`, `text_tokens`, `global_embedding` and checks every shape,
// range and value against the model's config (InputError naming the file and the input).
ForwardInputs read_forward_inputs(const io::NpzReader& npz, const model_io::Config& config);

// x0 [B, N, C] in normalised units.
std::vector<float> forward(const Denoiser& denoiser, const ForwardInputs& in);

}  // namespace sigcl::model
