// Harness cases for linear layers (gemm.h): each candidate, the tuned choice, each epilogue,
// edge shapes and strided views, against an Eigen reference computed in double precision.
#include <Eigen/Dense>
#include <cmath>
#include <memory>

#include "host/ops/gemm.h"
#include "host/ops_harness/harness.h"

namespace sigcl::ops {
namespace {

struct GemmSpec {
  int M, N, K;
  std::optional<GemmVariant> variant;  // nullopt: the tuned choice
  Activation act = Activation::none;
  bool residual = false;
  bool strided = false;  // offsets and leading dimensions wider than the matrices
  int check_rows = 0;    // > 0: compare only this many rows spread over M (giant shapes)
  std::optional<GemmTiledConfig> tiled = std::nullopt;  // with variant tiled: this geometry
  int panel_width = 0;  // with variant cpu: panels of this width (0: the device's)
};

struct Layout {
  long x_off = 0, y_off = 0, r_off = 0;
  int ldx, ldy, ldr;
};

Layout layout_of(const GemmSpec& s) {
  if (!s.strided) return {0, 0, 0, s.K, s.N, s.N};
  return {3, 7, 2, s.K + 5, s.N + 3, s.N + 9};
}

std::string act_name(Activation a) {
  return a == Activation::gelu ? "gelu" : a == Activation::silu ? "silu" : "";
}

std::string shape_of(const GemmSpec& s) {
  std::string t = "m=" + std::to_string(s.M) + " n=" + std::to_string(s.N) +
                  " k=" + std::to_string(s.K) + " " +
                  (s.variant ? variant_name(*s.variant) : "tuned");
  if (s.act != Activation::none) t += " " + act_name(s.act);
  if (s.residual) t += " +res";
  if (s.strided) t += " strided";
  if (s.tiled) t += " " + s.tiled->name();
  if (s.panel_width) t += " panel=" + std::to_string(s.panel_width);
  return t;
}

double activate(double v, Activation a) {
  if (a == Activation::gelu) return 0.5 * v * (1.0 + std::erf(v / std::sqrt(2.0)));
  if (a == Activation::silu) return v / (1.0 + std::exp(-v));
  return v;
}

// Everything a run needs, on the host and on the device.
struct GemmFixture {
  GemmSpec spec;
  Layout lay;
  std::vector<float> W, b, x, r, y_init;
  PackedLinear layer;
  cl::Buffer dx, dy, dr;

  GemmFixture(cl::Context& ctx, const GemmSpec& s) : spec(s), lay(layout_of(s)) {
    W = random_floats(std::size_t(s.N) * s.K, 21, -0.5f, 0.5f);
    b = random_floats(s.N, 22, -0.5f, 0.5f);
    x = random_floats(lay.x_off + std::size_t(s.M) * lay.ldx, 23, -1.0f, 1.0f);
    // Y starts as a sentinel so writes outside the view show up.
    y_init.assign(lay.y_off + std::size_t(s.M) * lay.ldy, 12345.0f);
    PrepareOptions opt;
    opt.variant = s.variant;
    opt.tiled = s.tiled;
    opt.panel_width = s.panel_width;
    layer = prepare_linear(ctx, W.data(), b.data(), s.N, s.K, opt);
    dx = ctx.upload(x);
    dy = ctx.upload(y_init);
    if (s.residual) {
      r = random_floats(lay.r_off + std::size_t(s.M) * lay.ldr, 24, -2.0f, 2.0f);
      dr = ctx.upload(r);
    }
  }

  LinearArgs args() const {
    LinearArgs a;
    a.M = spec.M;
    a.x = {&dx, lay.x_off, lay.ldx};
    a.y = {&dy, lay.y_off, lay.ldy};
    if (spec.residual) a.residual = {&dr, lay.r_off, lay.ldr};
    a.act = spec.act;
    return a;
  }

  void run(cl::Context& ctx) const { linear(ctx, layer, args()); }
};

// Reference rows `rows` of Y; compares them and checks every element outside Y's view kept
// its sentinel.
OpCheck check(cl::Context& ctx, const GemmFixture& f) {
  const GemmSpec& s = f.spec;
  const Layout& l = f.lay;
  f.run(ctx);
  const auto y = ctx.download<float>(f.dy, f.y_init.size());
  std::vector<int> rows;
  const int n_rows = s.check_rows > 0 ? std::min(s.check_rows, s.M) : s.M;
  for (int i = 0; i < n_rows; ++i)
    rows.push_back(n_rows == s.M ? i : int((long long)i * (s.M - 1) / (n_rows - 1)));
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor X(rows.size(), s.K);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int k = 0; k < s.K; ++k) X(i, k) = f.x[l.x_off + std::size_t(rows[i]) * l.ldx + k];
  const RowMajor W =
      Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          f.W.data(), s.N, s.K)
          .cast<double>();
  const RowMajor ref = X * W.transpose();
  std::vector<float> got, want;
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int n = 0; n < s.N; ++n) {
      double v = activate(ref(i, n) + f.b[n], s.act);
      if (s.residual) v += f.r[l.r_off + std::size_t(rows[i]) * l.ldr + n];
      want.push_back(float(v));
      got.push_back(y[l.y_off + std::size_t(rows[i]) * l.ldy + n]);
    }
  OpCheck c{relative_max_error(got, want), 2e-5, "max|d|/max|ref|"};
  for (std::size_t i = 0; i < y.size(); ++i) {
    const long e = long(i) - l.y_off;
    const bool inside = e >= 0 && e / l.ldy < s.M && e % l.ldy < s.N;
    if (!inside && y[i] != f.y_init[i]) c.error = INFINITY;  // wrote outside the view
  }
  return c;
}

OpCase make_case(const GemmSpec& s) {
  OpCase c;
  c.op = "gemm";
  c.shape = shape_of(s);
  c.dims = {{"m", s.M}, {"n", s.N}, {"k", s.K}};
  c.flops = 2.0 * s.M * s.N * s.K;
  c.bytes = 4.0 * (double(s.M) * s.K + double(s.N) * s.K + double(s.M) * s.N);
  c.test = [s](cl::Context& ctx) { return check(ctx, GemmFixture(ctx, s)); };
  c.perf = [s](cl::Context& ctx) {
    auto f = std::make_shared<GemmFixture>(ctx, s);
    return std::function<void()>([&ctx, f] { f->run(ctx); });
  };
  if (!s.variant)
    c.tuned_choice = [s](cl::Context& ctx) {
      const GemmFixture f(ctx, s);
      const int b = gemm_bucket(s.M);
      const GemmVariant v = f.layer.variant[b];
      return std::string(variant_name(v)) +
             (v == GemmVariant::tiled ? " " + f.layer.tiled[b].name() : std::string());
    };
  return c;
}

}  // namespace

std::vector<OpCase> gemm_cases() {
  using A = Activation;
  std::vector<OpCase> cases;
  // Edges, for every candidate: M = 1, one window (197), 1579 rows; odd N; K not a multiple of
  // 8; N = K = 1; K > 512 (the CPU kernel's partial sums through Y) with a one-column last
  // panel; each epilogue; offsets and leading dimensions wider than the matrices.
  for (auto v : {GemmVariant::cpu, GemmVariant::tiled, GemmVariant::clblast}) {
    cases.push_back(make_case({1, 77, 45, v, A::silu, false, true}));
    cases.push_back(make_case({197, 77, 45, v, A::gelu, true, true}));
    cases.push_back(make_case({1579, 129, 67, v, A::none, false, false}));
    cases.push_back(make_case({5, 1, 1, v, A::none, true, false}));
    cases.push_back(make_case({13, 33, 600, v, A::gelu, true, true}));
  }
  // The cpu kernel's register tile at both widths (gemm_cpu.cl: 6 × 16 for 8-float vector
  // registers, 6 × 64 for 16-float ones), whichever the device takes, over the same edges.
  for (int pw : {16, 64}) {
    const auto v = GemmVariant::cpu;
    cases.push_back(make_case({1, 77, 45, v, A::silu, false, true, 0, std::nullopt, pw}));
    cases.push_back(make_case({197, 77, 45, v, A::gelu, true, true, 0, std::nullopt, pw}));
    cases.push_back(make_case({131, 129, 67, v, A::none, false, false, 0, std::nullopt, pw}));
    cases.push_back(make_case({13, 33, 600, v, A::gelu, true, true, 0, std::nullopt, pw}));
  }
  // Every geometry of the tiled kernel's search space (gemm_tiled_config.h) over the same
  // edges: M = 1 and N, K below one tile; M, N, K not multiples of any tile or K step.
  for (const auto& t : gemm_tiled_configs()) {
    const auto v = GemmVariant::tiled;
    cases.push_back(make_case({1, 77, 45, v, A::silu, false, true, 0, t}));
    cases.push_back(make_case({197, 77, 45, v, A::gelu, true, true, 0, t}));
    cases.push_back(make_case({131, 129, 67, v, A::none, false, false, 0, t}));
    cases.push_back(make_case({5, 1, 1, v, A::none, true, false, 0, t}));
    cases.push_back(make_case({13, 33, 70, v, A::gelu, true, true, 0, t}));
  }
  // The transformer layer (docs/design.md#denoiser, paper config) on 8 windows of 197 tokens: each
  // candidate and the tuned choice. Their tests compare 64 rows spread over M.
  const int transformer[4][2] = {{1536, 512}, {512, 512}, {1024, 512}, {512, 1024}};
  const std::optional<GemmVariant> each[] = {std::nullopt, GemmVariant::cpu, GemmVariant::tiled,
                                             GemmVariant::clblast};
  for (auto [n, k] : transformer)
    for (auto v : each) cases.push_back(make_case({1576, n, k, v, A::none, false, false, 64}));
  // The tuned choice with the model's epilogues: QKV, out-projection + residual, FF1 + GELU,
  // FF2 + residual on one window, and the timestep MLP on one row.
  cases.push_back(make_case({197, 1536, 512, std::nullopt, A::none, false, false}));
  cases.push_back(make_case({197, 512, 512, std::nullopt, A::none, true, true}));
  cases.push_back(make_case({197, 1024, 512, std::nullopt, A::gelu, false, false}));
  cases.push_back(make_case({197, 512, 1024, std::nullopt, A::none, true, false}));
  cases.push_back(make_case({1, 512, 512, std::nullopt, A::silu, false, false}));
  return cases;
}

}  // namespace sigcl::ops
