// Harness cases for gelu / silu: float64 scalar references per element.
#include <cmath>

#include "host/ops/activation.h"
#include "host/ops_harness/case_support.h"

namespace sigcl::ops {
namespace {

double gelu_ref(double x) { return 0.5 * x * (1.0 + std::erf(x / std::sqrt(2.0))); }
double silu_ref(double x) { return x / (1.0 + std::exp(-x)); }

// offset > 0 runs in place on a slice of a larger buffer (x and y the same, equal offsets).
OpCase make_case(bool is_gelu, int n, int offset) {
  const std::string op = is_gelu ? "gelu" : "silu";
  const std::string shape =
      "n=" + std::to_string(n) + (offset ? " in-place offset=" + std::to_string(offset) : "");
  return prepared_case(op, shape, {{"n", n}}, 2.0 * n * sizeof(float), 0, [=](cl::Context& ctx) {
    const std::size_t total = std::size_t(offset) + n;
    auto x = random_floats(total, 31, -8, 8);
    auto bufs = upload_all(ctx, {&x});
    const int out = add_output(ctx, bufs, offset > 0, 0, total);
    PreparedCase p;
    p.run = [&ctx, bufs, out, is_gelu, n, offset] {
      auto& b = *bufs;
      if (is_gelu)
        gelu(ctx, b[0], b[out], n, offset, offset);
      else
        silu(ctx, b[0], b[out], n, offset, offset);
    };
    p.check = [=, &ctx] {
      auto got = ctx.download<float>((*bufs)[out], total);
      std::vector<float> ref = x;
      for (std::size_t i = offset; i < total; ++i)
        ref[i] = float(is_gelu ? gelu_ref(x[i]) : silu_ref(x[i]));
      // The elements before the offset must be untouched; the written part compared.
      if (offset && !std::equal(got.begin(), got.begin() + offset, x.begin()))
        return OpCheck{INFINITY, 1e-6, "max|d|/max|ref| (prefix changed)"};
      got.erase(got.begin(), got.begin() + offset);
      ref.erase(ref.begin(), ref.begin() + offset);
      // Scale floor 1: GELU's far negative tail is ~1e-6 with the cancellation of 1 + erf in
      // fp32 (as torch computes it), so a lone small value must not count as a relative error.
      return OpCheck{relative_max_error(got, ref, 1.0), 1e-6, "max|d|/max(max|ref|,1)"};
    };
    return p;
  });
}

}  // namespace

std::vector<OpCase> activation_cases() {
  // 1576 × 1024: the FFN hidden activations of 8 windows; odd sizes exercise the bounds guard.
  return {make_case(true, 1, 0),           make_case(true, 1579 * 1024 + 3, 0),
          make_case(true, 197, 5),         make_case(true, 1576 * 1024, 0),
          make_case(false, 1, 0),          make_case(false, 1579 * 64 + 3, 7),
          make_case(false, 1576 * 1024, 0)};
}

}  // namespace sigcl::ops
