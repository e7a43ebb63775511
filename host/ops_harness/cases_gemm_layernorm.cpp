// Harness cases for the LayerNorm folded into the GEMMs (gemm.h, LayerNormInput): a producer
// writes S = X0·W0ᵀ + b0 + R0 and its row statistics; one consumer computes
// act(LN(S)·W1ᵀ + b1) from S's raw rows (the layer prepared after the LayerNorm), another
// Z·W2ᵀ + b2 + LN(S) (the LayerNorm on the residual). References in double precision: S from the
// inputs, both consumers from the device's S, so each stage is checked on its own.
#include <cmath>

#include "host/ops/gemm.h"
#include "host/ops/layernorm.h"
#include "host/ops_harness/case_support.h"

namespace sigcl::ops {
namespace {

struct LnSpec {
  int M, D, N1, K0;
  Activation act = Activation::none;
};

double act_of(double v, Activation a) {
  if (a == Activation::gelu) return 0.5 * v * (1.0 + std::erf(v / std::sqrt(2.0)));
  if (a == Activation::silu) return v / (1.0 + std::exp(-v));
  return v;
}

// Row-major A [rows, k] times Bᵀ, B [cols, k], plus bias, in double.
std::vector<double> times_transposed(const std::vector<float>& A, const std::vector<float>& B,
                                     const std::vector<float>& bias, int rows, int cols, int k) {
  std::vector<double> out(std::size_t(rows) * cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      double s = bias[j];
      for (int q = 0; q < k; ++q)
        s += double(A[std::size_t(i) * k + q]) * B[std::size_t(j) * k + q];
      out[std::size_t(i) * cols + j] = s;
    }
  return out;
}

std::vector<float> layernorm_of(const std::vector<float>& S, const std::vector<float>& gamma,
                                const std::vector<float>& beta, int rows, int D) {
  std::vector<float> out(S.size());
  for (int i = 0; i < rows; ++i) {
    double mean = 0, m2 = 0;
    for (int c = 0; c < D; ++c) mean += S[std::size_t(i) * D + c];
    mean /= D;
    for (int c = 0; c < D; ++c) {
      const double d = S[std::size_t(i) * D + c] - mean;
      m2 += d * d;
    }
    const double inv = 1.0 / std::sqrt(m2 / D + double(kLayerNormEps));
    for (int c = 0; c < D; ++c)
      out[std::size_t(i) * D + c] =
          float((S[std::size_t(i) * D + c] - mean) * inv * gamma[c] + beta[c]);
  }
  return out;
}

OpCase make_case(const LnSpec& s) {
  const int K2 = 37;  // the residual consumer's own K
  std::string shape = "m=" + std::to_string(s.M) + " d=" + std::to_string(s.D) +
                      " n=" + std::to_string(s.N1) + " k=" + std::to_string(s.K0);
  if (s.act == Activation::gelu) shape += " gelu";
  const double flops = 2.0 * s.M * (double(s.D) * s.K0 + double(s.N1) * s.D + double(s.D) * K2);
  const double bytes = 4.0 * s.M * (s.K0 + 3.0 * s.D + s.N1 + K2);
  return prepared_case(
      "gemm_layernorm", shape, {{"m", s.M}, {"d", s.D}, {"n", s.N1}, {"k", s.K0}}, bytes, flops,
      [s, K2](cl::Context& ctx) {
        const std::size_t M = s.M, D = s.D;
        auto x0 = random_floats(M * s.K0, 31, -1.0f, 1.0f);
        auto w0 = random_floats(D * s.K0, 32, -0.5f, 0.5f), b0 = random_floats(D, 33, -0.5f, 0.5f);
        // Row means of ~3 against σ ~1.5: the fold's μ·c subtraction is exercised.
        auto r0 = random_floats(M * D, 34, 2.0f, 4.0f);
        auto w1 = random_floats(std::size_t(s.N1) * D, 35, -0.5f, 0.5f);
        auto b1 = random_floats(s.N1, 36, -0.5f, 0.5f);
        auto z = random_floats(M * K2, 37, -1.0f, 1.0f);
        auto w2 = random_floats(D * K2, 38, -0.5f, 0.5f), b2 = random_floats(D, 39, -0.5f, 0.5f);
        auto gamma = random_floats(D, 40, 0.5f, 1.5f), beta = random_floats(D, 41, -0.5f, 0.5f);

        PrepareOptions cpu;
        cpu.variant = GemmVariant::cpu;
        auto producer = std::make_shared<PackedLinear>(
            prepare_linear(ctx, w0.data(), b0.data(), s.D, s.K0, cpu));
        auto after_ln = std::make_shared<PackedLinear>(prepare_linear_after_layernorm(
            ctx, w1.data(), b1.data(), gamma.data(), beta.data(), s.N1, s.D));
        auto residual_layer =
            std::make_shared<PackedLinear>(prepare_linear(ctx, w2.data(), b2.data(), s.D, K2, cpu));
        auto bufs = upload_all(ctx, {&x0, &r0, &z});
        const std::size_t stats = gemm_stats_floats(s.M, s.D, producer->panel_width);
        bufs->push_back(ctx.alloc(M * D * sizeof(float)));     // 3: S
        bufs->push_back(ctx.alloc(stats * sizeof(float)));     // 4: stats
        bufs->push_back(ctx.alloc(M * s.N1 * sizeof(float)));  // 5: Y1
        bufs->push_back(ctx.alloc(M * D * sizeof(float)));     // 6: Y2
        bufs->push_back(pad_to_panels(ctx, gamma));            // 7
        bufs->push_back(pad_to_panels(ctx, beta));             // 8

        PreparedCase p;
        p.run = [&ctx, bufs, producer, after_ln, residual_layer, s] {
          auto& b = *bufs;
          LinearArgs make = LinearArgs::dense(s.M, b[0], b[3]);
          make.residual.buffer = &b[1];
          make.stats_out = &b[4];
          linear(ctx, *producer, make);
          LinearArgs x_side = LinearArgs::dense(s.M, b[3], b[5], s.act);
          x_side.x_ln = {&b[4], nullptr, nullptr, kLayerNormEps};
          linear(ctx, *after_ln, x_side);
          LinearArgs r_side = LinearArgs::dense(s.M, b[2], b[6]);
          r_side.residual.buffer = &b[3];
          r_side.residual_ln = {&b[4], &b[7], &b[8], kLayerNormEps};
          linear(ctx, *residual_layer, r_side);
        };
        p.check = [=, &ctx] {
          auto& b = *bufs;
          std::vector<float> got = ctx.download<float>(b[3], M * D), want(M * D);
          const auto S_ref = times_transposed(x0, w0, b0, s.M, s.D, s.K0);
          for (std::size_t i = 0; i < M * D; ++i) want[i] = float(S_ref[i] + r0[i]);
          OpCheck c = relative_check(got, want, 2e-5);
          const std::vector<float> S = got;  // the consumers' references start from the device's S
          const auto ln = layernorm_of(S, gamma, beta, s.M, s.D);
          const auto y1_ref = times_transposed(ln, w1, b1, s.M, s.N1, s.D);
          std::vector<float> y1(y1_ref.size());
          for (std::size_t i = 0; i < y1.size(); ++i) y1[i] = float(act_of(y1_ref[i], s.act));
          const OpCheck c1 = relative_check(ctx.download<float>(b[5], y1.size()), y1, 2e-5);
          const auto y2_ref = times_transposed(z, w2, b2, s.M, s.D, K2);
          std::vector<float> y2(y2_ref.size());
          for (std::size_t i = 0; i < y2.size(); ++i) y2[i] = float(y2_ref[i] + ln[i]);
          const OpCheck c2 = relative_check(ctx.download<float>(b[6], y2.size()), y2, 2e-5);
          // The worst of the three stages, relative to its tolerance.
          for (const OpCheck& o : {c1, c2})
            if (o.error / o.tolerance > c.error / c.tolerance) c = o;
          return c;
        };
        return p;
      });
}

}  // namespace

std::vector<OpCase> gemm_layernorm_cases() {
  // One row; D not a multiple of the panels (16 or 64 columns: partial statistics, masked epilogue
  // loads) with N below one panel; the paper's layer shapes on one window (QKV after norm2, FF1
  // with GELU after norm1) and on eight.
  return {make_case({1, 512, 77, 45}),
          make_case({13, 77, 33, 20, Activation::gelu}),
          make_case({197, 130, 129, 67}),
          make_case({197, 512, 1536, 64}),
          make_case({197, 512, 1024, 64, Activation::gelu}),
          make_case({1576, 512, 1024, 64, Activation::gelu})};
}

}  // namespace sigcl::ops
