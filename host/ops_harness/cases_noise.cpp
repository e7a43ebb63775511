// Harness cases for noise_normal and ddim_step: the float64 host Philox of philox_host.h and the
// literal DDIM formula of docs/sampling.md as references.
#include <cmath>

#include "host/ops/ddim.h"
#include "host/ops/philox_host.h"
#include "host/ops_harness/case_support.h"

namespace sigcl::ops {
namespace {

constexpr std::uint64_t kSeed = 0x0123456789abcdefULL;  // both key words non-zero

// Window b of the batch is window b % 3 of utterance 7 + b / 3: several windows per
// utterance, and ids that differ from batch positions.
std::vector<int> case_windows(int B) {
  std::vector<int> w(B);
  for (int b = 0; b < B; ++b) w[b] = b % 3;
  return w;
}
std::vector<int> case_utterances(int B) {
  std::vector<int> u(B);
  for (int b = 0; b < B; ++b) u[b] = 7 + b / 3;
  return u;
}

std::vector<float> host_noise(int B, int n, std::uint32_t stream) {
  const auto w = case_windows(B), u = case_utterances(B);
  std::vector<float> z(std::size_t(B) * n);
  for (int b = 0; b < B; ++b) noise_window(kSeed, u[b], w[b], stream, &z[std::size_t(b) * n], n);
  return z;
}

std::string motion_shape(int B, int W, int C) {
  return "B=" + std::to_string(B) + " W=" + std::to_string(W) + " C=" + std::to_string(C);
}

// The ids live in the first two buffers of every noise-keyed case.
NoiseKey case_key(const DeviceBuffers& bufs, std::uint32_t stream) {
  return {kSeed, stream, &(*bufs)[0], &(*bufs)[1]};
}
DeviceBuffers key_buffers(cl::Context& ctx, int B) {
  auto bufs = device_buffers();
  bufs->push_back(ctx.upload(case_windows(B)));
  bufs->push_back(ctx.upload(case_utterances(B)));
  return bufs;
}

OpCase noise_case(int B, int W, int C) {
  const int n = W * C;
  return prepared_case(
      "noise_normal", motion_shape(B, W, C), {{"B", B}, {"W", W}, {"C", C}},
      double(B) * n * sizeof(float), 0, [=](cl::Context& ctx) {
        auto bufs = key_buffers(ctx, B);
        bufs->push_back(ctx.alloc(std::size_t(B) * n * sizeof(float)));
        PreparedCase p;
        p.run = [&ctx, bufs, B, n] { noise_normal(ctx, case_key(bufs, 0), (*bufs)[2], B, n); };
        p.check = [=, &ctx] {
          // fp32 against float64: measured 4.8e-7 (1 ulp of the largest |z| ≈ 5), margin 4×.
          return absolute_check(ctx.download<float>((*bufs)[2], std::size_t(B) * n),
                                host_noise(B, n, 0), 2e-6);
        };
        return p;
      });
}

// x0_layout with_token: x0_hat read from a [B, W+1, C] buffer with token rows (as motion_out
// writes it). in_place: x_prev is x_t's buffer. eta > 0 draws z inline from stream 3.
OpCase ddim_case(int B, int W, int C, bool with_token, bool in_place, double eta, double ab_t,
                 double ab_prev) {
  const int n = W * C;
  const RowLayout layout = with_token ? RowLayout::with_token(W) : RowLayout::plain(W);
  const std::string shape = motion_shape(B, W, C) + (with_token ? " x0-token-rows" : "") +
                            (in_place ? " in-place" : "") + (eta > 0 ? " eta=1" : "") +
                            (ab_prev == 1.0 ? " last" : "");
  const std::uint32_t stream = 3;
  return prepared_case(
      "ddim_step", shape, {{"B", B}, {"W", W}, {"C", C}}, 3.0 * B * n * sizeof(float), 0,
      [=](cl::Context& ctx) {
        const std::size_t total = std::size_t(B) * n, x0_n = std::size_t(layout.rows(B)) * C;
        auto x_t = random_floats(total, 101, -3, 3), x0 = random_floats(x0_n, 102, -2, 2);
        auto bufs = key_buffers(ctx, B);
        bufs->push_back(ctx.upload(x_t));
        bufs->push_back(ctx.upload(x0));
        const int out = add_output(ctx, bufs, in_place, 2, total);
        const DdimCoefficients co = ddim_coefficients(ab_t, ab_prev, eta);
        PreparedCase p;
        p.run = [&ctx, bufs, layout, out, co, B, W, C, stream] {
          auto& b = *bufs;
          const NoiseKey key = case_key(bufs, stream);
          ddim_step(ctx, b[2], b[3], layout, b[out], B, W, C, co, co.sigma > 0 ? &key : nullptr);
        };
        p.check = [=, &ctx] {
          const auto z = co.sigma > 0 ? host_noise(B, n, stream) : std::vector<float>(total, 0.0f);
          std::vector<float> ref(total);
          for (int b = 0; b < B; ++b)
            for (int e = 0; e < n; ++e) {
              const std::size_t i = std::size_t(b) * n + e;
              const double xt = x_t[i];
              const double x0h =
                  x0[(std::size_t(b) * layout.rows_per_window + layout.row_offset) * C + e];
              const double eps = (xt / std::sqrt(ab_t) - x0h) / std::sqrt(1.0 / ab_t - 1.0);
              ref[i] =
                  float(std::sqrt(ab_prev) * x0h +
                        std::sqrt(1.0 - ab_prev - co.sigma * co.sigma) * eps + co.sigma * z[i]);
            }
          return relative_check(ctx.download<float>((*bufs)[out], total), ref, 1e-6);
        };
        return p;
      });
}

}  // namespace

std::vector<OpCase> noise_cases() {
  // W·C = 66052 leaves a partial group of 32 at each window's end; n = 7 is all partial.
  // 256 windows (68 MB) is the DRAM-sized case: beyond what the caches hold.
  return {noise_case(1, 1, 7), noise_case(5, 196, 337), noise_case(8, 196, 337),
          noise_case(64, 196, 337), noise_case(256, 196, 337)};
}

std::vector<OpCase> ddim_cases() {
  return {ddim_case(1, 1, 7, false, false, 0, 0.3, 0.5),
          ddim_case(3, 197, 337, true, true, 0, 0.02, 0.05),
          ddim_case(3, 196, 337, true, true, 1.0, 0.3, 0.5),
          ddim_case(2, 13, 5, false, false, 1.0, 0.6, 0.7),
          ddim_case(4, 196, 337, false, true, 1.0, 0.9, 1.0),
          ddim_case(8, 196, 337, true, true, 0, 0.3, 0.5),
          ddim_case(64, 196, 337, true, true, 0, 0.3, 0.5),
          ddim_case(8, 196, 337, true, true, 1.0, 0.3, 0.5),
          ddim_case(64, 196, 337, true, true, 1.0, 0.3, 0.5),
          // DRAM-sized: 3 × 68 MB of traffic.
          ddim_case(256, 196, 337, true, true, 0, 0.3, 0.5)};
}

}  // namespace sigcl::ops
