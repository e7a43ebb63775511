// Harness cases for conv1d: a float64 scalar reference (torch Conv1d semantics), layer by layer
// and over the paper's whole audio-encoder stack.
#include <cmath>

#include "host/ops/conv1d.h"
#include "host/ops_harness/case_support.h"

namespace sigcl::ops {
namespace {

struct Layer {
  int out_channels, kernel, stride, padding;
};

// The reference stack of docs/design.md#denoiser (1 s of 24 kHz audio → 30 frames, stride 800).
const std::vector<Layer> kPaperStack = {
    {32, 5, 5, 0}, {64, 5, 5, 0}, {64, 8, 4, 2}, {128, 8, 4, 2}, {64, 4, 2, 1}};

Conv1dShape shape_of(int B, int Cin, int Lin, const Layer& l) {
  return {B, Cin, Lin, l.out_channels, l.kernel, l.stride, l.padding};
}

// y channels-first [B, Cout, Lout] in float64.
std::vector<double> conv_reference(const std::vector<double>& x, const std::vector<float>& w,
                                   const std::vector<float>& bias, const Conv1dShape& s,
                                   bool silu) {
  const int Lout = s.out_length();
  std::vector<double> y(std::size_t(s.batch) * s.out_channels * Lout);
  for (int b = 0; b < s.batch; ++b)
    for (int co = 0; co < s.out_channels; ++co)
      for (int t = 0; t < Lout; ++t) {
        double acc = bias[co];
        for (int ci = 0; ci < s.in_channels; ++ci)
          for (int k = 0; k < s.kernel; ++k) {
            const int p = t * s.stride + k - s.padding;
            if (p < 0 || p >= s.in_length) continue;
            acc += double(w[(std::size_t(co) * s.in_channels + ci) * s.kernel + k]) *
                   x[(std::size_t(b) * s.in_channels + ci) * s.in_length + p];
          }
        if (silu) acc = acc / (1.0 + std::exp(-acc));
        y[(std::size_t(b) * s.out_channels + co) * Lout + t] = acc;
      }
  return y;
}

double conv_flops(const Conv1dShape& s) {
  return 2.0 * s.batch * s.out_channels * s.out_length() * s.in_channels * s.kernel;
}

// A chain of layers (SiLU between them, none after the last); the last one writes time-major
// into a column slice of width out_ld at column 0, as the model's c = [a; s] wants.
OpCase stack_case(const std::string& name, int B, int Cin, int Lin,
                  const std::vector<Layer>& layers, int out_ld) {
  std::vector<Conv1dShape> shapes;
  double flops = 0;
  for (int i = 0, c = Cin, L = Lin; i < int(layers.size()); ++i) {
    shapes.push_back(shape_of(B, c, L, layers[i]));
    flops += conv_flops(shapes.back());
    c = layers[i].out_channels;
    L = shapes.back().out_length();
  }
  const Conv1dShape last = shapes.back();
  const int Lout = last.out_length(), Cout = last.out_channels;
  const std::string shape = name + " B=" + std::to_string(B) + " Lin=" + std::to_string(Lin) +
                            " -> " + std::to_string(Lout) + "x" + std::to_string(Cout);
  return prepared_case(
      "conv1d", shape, {{"B", B}, {"Lin", Lin}, {"layers", long(layers.size())}}, 0, flops,
      [=](cl::Context& ctx) {
        auto x = random_floats(std::size_t(B) * Cin * Lin, 81);
        std::vector<std::vector<float>> w, bias;
        auto bufs = device_buffers();
        bufs->push_back(ctx.upload(x));
        for (std::size_t i = 0; i < shapes.size(); ++i) {
          const auto& s = shapes[i];
          // Kaiming-like scale keeps activations O(1) through the stack.
          const float a = 1.0f / std::sqrt(float(s.in_channels * s.kernel));
          w.push_back(
              random_floats(std::size_t(s.out_channels) * s.in_channels * s.kernel, 82 + i, -a, a));
          bias.push_back(random_floats(s.out_channels, 90 + i, -0.1f, 0.1f));
          bufs->push_back(ctx.upload(w.back()));
          bufs->push_back(ctx.upload(bias.back()));
          const bool is_last = i + 1 == shapes.size();
          bufs->push_back(ctx.alloc(is_last ? std::size_t(B) * Lout * out_ld * sizeof(float)
                                            : std::size_t(B) * s.out_channels * s.out_length() *
                                                  sizeof(float)));
        }
        PreparedCase p;
        p.run = [&ctx, bufs, shapes, out_ld] {
          auto& b = *bufs;
          for (std::size_t i = 0; i < shapes.size(); ++i) {
            const bool is_last = i + 1 == shapes.size();
            const cl::Buffer& in = i == 0 ? b[0] : b[3 * i];
            conv1d(ctx, in, b[3 * i + 1], b[3 * i + 2], b[3 * i + 3], shapes[i], !is_last,
                   is_last ? ConvLayout::TimeMajor : ConvLayout::ChannelsFirst, 0, out_ld);
          }
        };
        p.check = [=, &ctx] {
          std::vector<double> h(x.begin(), x.end());
          for (std::size_t i = 0; i < shapes.size(); ++i)
            h = conv_reference(h, w[i], bias[i], shapes[i], i + 1 != shapes.size());
          const auto got = ctx.download<float>(bufs->back(), std::size_t(B) * Lout * out_ld);
          // Compare the written columns [0, Cout) of the time-major rows.
          std::vector<float> g, ref;
          for (int b = 0; b < B; ++b)
            for (int t = 0; t < Lout; ++t)
              for (int co = 0; co < Cout; ++co) {
                g.push_back(got[(std::size_t(b) * Lout + t) * out_ld + co]);
                ref.push_back(float(h[(std::size_t(b) * Cout + co) * Lout + t]));
              }
          return relative_check(g, ref, 1e-5);
        };
        return p;
      });
}

// One layer (time-major out, no SiLU: the stacks cover channels-first and SiLU).
OpCase layer_case(int B, int Cin, int Lin, const Layer& l) {
  return stack_case("layer k" + std::to_string(l.kernel) + "s" + std::to_string(l.stride) + "p" +
                        std::to_string(l.padding) + " " + std::to_string(Cin) + "->" +
                        std::to_string(l.out_channels),
                    B, Cin, Lin, {l}, l.out_channels);
}

}  // namespace

std::vector<OpCase> conv1d_cases() {
  std::vector<OpCase> cases;
  // The paper stack on 1 s of audio (24000 → 30 frames), and on an odd length with odd channel
  // counts and a padding larger than the stride.
  cases.push_back(stack_case("paper-stack", 2, 1, 24000, kPaperStack, 128));
  cases.push_back(
      stack_case("odd-stack", 1, 3, 24007, {{37, 5, 5, 0}, {13, 7, 3, 4}, {9, 3, 1, 1}}, 11));
  // The heavy middle layers at the length of one 196-frame window (156800 samples → 31360 →
  // 6272 → 1568 → 392).
  cases.push_back(layer_case(1, 32, 31360, kPaperStack[1]));
  cases.push_back(layer_case(1, 64, 6272, kPaperStack[2]));
  cases.push_back(layer_case(1, 64, 1568, kPaperStack[3]));
  return cases;
}

}  // namespace sigcl::ops
