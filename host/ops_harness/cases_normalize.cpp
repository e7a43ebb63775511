// Harness cases for normalise / denormalise: a scalar reference per element.
#include "host/ops/normalize.h"
#include "host/ops_harness/harness.h"

namespace sigcl::ops {
namespace {

OpCase make_case(bool inverse, int rows, int C) {
  OpCase c;
  c.op = inverse ? "denormalize" : "normalize";
  c.shape = "rows=" + std::to_string(rows) + " C=" + std::to_string(C);
  c.dims = {{"rows", rows}, {"C", C}};
  c.bytes = 2.0 * rows * C * sizeof(float);
  auto inputs = [rows, C] {
    auto x = random_floats(std::size_t(rows) * C, 11, -3, 3);
    auto mean = random_floats(C, 12, -1, 1);
    auto std = random_floats(C, 13, 0.05f, 2.0f);
    return std::make_tuple(x, mean, std);
  };
  auto run = [inverse, rows, C](cl::Context& ctx, const cl::Buffer& x, const cl::Buffer& mean,
                                const cl::Buffer& std, const cl::Buffer& y) {
    if (inverse)
      denormalize(ctx, x, mean, std, y, rows, C);
    else
      normalize(ctx, x, mean, std, y, rows, C);
  };
  c.test = [=](cl::Context& ctx) {
    auto [x, mean, std] = inputs();
    std::vector<float> ref(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::size_t f = i % C;
      ref[i] = inverse ? x[i] * std[f] + mean[f] : (x[i] - mean[f]) / std[f];
    }
    cl::Buffer dx = ctx.upload(x), dm = ctx.upload(mean), ds = ctx.upload(std);
    cl::Buffer dy = ctx.alloc(x.size() * sizeof(float));
    run(ctx, dx, dm, ds, dy);
    return OpCheck{relative_max_error(ctx.download<float>(dy, x.size()), ref), 1e-6,
                   "max|d|/max|ref|"};
  };
  c.perf = [=](cl::Context& ctx) {
    auto [x, mean, std] = inputs();
    auto bufs = std::make_shared<std::array<cl::Buffer, 4>>(std::array<cl::Buffer, 4>{
        ctx.upload(x), ctx.upload(mean), ctx.upload(std), ctx.alloc(x.size() * sizeof(float))});
    return std::function<void()>(
        [&ctx, bufs, run] { run(ctx, (*bufs)[0], (*bufs)[1], (*bufs)[2], (*bufs)[3]); });
  };
  return c;
}

}  // namespace

std::vector<OpCase> normalize_cases() {
  // 337 = C of the paper rig; 1 row and an odd row count exercise the bounds guard.
  return {make_case(false, 1, 337), make_case(false, 197 * 3, 337), make_case(true, 1, 7),
          make_case(true, 196 * 8, 337)};
}

}  // namespace sigcl::ops
