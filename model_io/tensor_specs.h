#pragma once
// The tensors a model of a given Config must hold: state_dict names and the shapes derived
// from the config (docs/design.md#denoiser).
#include <cstdint>
#include <string>
#include <vector>

#include "model_io/config.h"

namespace sigcl::model_io {

struct TensorSpec {
  std::string name;
  std::vector<std::int64_t> shape;
  bool parameter = true;  // false for the buffers pe, motion_mean, motion_std
};

// In state_dict order. The audio convs are nn.Sequential entries 0, 2, 4, ... (SiLU between).
std::vector<TensorSpec> expected_tensors(const Config& config);
std::string audio_conv_weight_name(std::size_t index);
std::string audio_conv_bias_name(std::size_t index);

}  // namespace sigcl::model_io
