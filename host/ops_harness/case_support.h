#pragma once
// Building blocks of the harness cases (cases_*.cpp): one setup shared by a case's test and
// its perf closure, so the two always run the same op on the same shapes.
#include <functional>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "host/ops_harness/harness.h"

namespace sigcl::ops {

// What a case's setup returns: `run` enqueues the op once on buffers the closures own;
// `check` (test only) downloads the result and compares it with the host reference.
struct PreparedCase {
  std::function<void()> run;
  std::function<OpCheck()> check;
};

// An OpCase whose test runs prepare → run → check and whose perf times `run`.
OpCase prepared_case(std::string op, std::string shape, std::map<std::string, long> dims,
                     double bytes, double flops, std::function<PreparedCase(cl::Context&)> prepare);

// Device buffers kept alive by the closures that use them.
using DeviceBuffers = std::shared_ptr<std::vector<cl::Buffer>>;
DeviceBuffers device_buffers();
// Device copies of the given host vectors, in order.
DeviceBuffers upload_all(cl::Context& ctx, std::initializer_list<const std::vector<float>*> host);
// Appends an output of `count` floats and returns its index, or returns `alias` (appending an
// empty placeholder) when the op runs in place on that buffer.
int add_output(cl::Context& ctx, const DeviceBuffers& bufs, bool in_place, int alias,
               std::size_t count);

// Deterministic int32 ids uniform in [lo, hi).
std::vector<int> random_ints(std::size_t n, unsigned seed, int lo, int hi);

// The comparison metrics of the cases.
OpCheck relative_check(const std::vector<float>& got, const std::vector<float>& ref,
                       double tolerance);
OpCheck absolute_check(const std::vector<float>& got, const std::vector<float>& ref,
                       double tolerance);

}  // namespace sigcl::ops
