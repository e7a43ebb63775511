#include "host/runtime/selftest.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "host/runtime/kernel_sources.h"

namespace sigcl::cl {

SelftestResult run_selftest(Context& ctx, const std::function<void(const std::string&)>& progress) {
  SelftestResult r;
  for (const auto& name : kernel_source_names()) {
    ctx.program(with_requirements(name));
    ++r.sources_built;
    if (progress) progress(name);
  }

  // 1000 is deliberately not a multiple of the local size: the bounds guard is exercised too.
  const int n = 1000;
  const float a = 1.5f;
  std::vector<float> x(n), y(n);
  for (int i = 0; i < n; ++i) {
    x[i] = 0.25f * static_cast<float>(i % 17) - 1.0f;
    y[i] = static_cast<float>(i) * 0.001f;
  }
  Buffer dx = ctx.upload(x), dy = ctx.upload(y);
  Kernel k = ctx.kernel("selftest.cl", "selftest_axpy");
  k.args(n, a, dx, dy);
  ctx.launch(k, Range(n), Range(64));
  const std::vector<float> got = ctx.download<float>(dy, n);
  for (int i = 0; i < n; ++i)
    r.max_abs_error = std::max(r.max_abs_error, double(std::fabs(got[i] - (a * x[i] + y[i]))));
  r.passed = r.max_abs_error <= 1e-6;
  return r;
}

}  // namespace sigcl::cl
