#include "host/ops_harness/case_support.h"

#include <random>

namespace sigcl::ops {

OpCase prepared_case(std::string op, std::string shape, std::map<std::string, long> dims,
                     double bytes, double flops,
                     std::function<PreparedCase(cl::Context&)> prepare) {
  OpCase c;
  c.op = std::move(op);
  c.shape = std::move(shape);
  c.dims = std::move(dims);
  c.bytes = bytes;
  c.flops = flops;
  c.test = [prepare](cl::Context& ctx) {
    PreparedCase p = prepare(ctx);
    p.run();
    return p.check();
  };
  c.perf = [prepare](cl::Context& ctx) { return prepare(ctx).run; };
  return c;
}

DeviceBuffers device_buffers() { return std::make_shared<std::vector<cl::Buffer>>(); }

DeviceBuffers upload_all(cl::Context& ctx, std::initializer_list<const std::vector<float>*> host) {
  auto bufs = device_buffers();
  for (const auto* v : host) bufs->push_back(ctx.upload(*v));
  return bufs;
}

int add_output(cl::Context& ctx, const DeviceBuffers& bufs, bool in_place, int alias,
               std::size_t count) {
  bufs->push_back(in_place ? cl::Buffer() : ctx.alloc(count * sizeof(float)));
  return in_place ? alias : int(bufs->size()) - 1;
}

std::vector<int> random_ints(std::size_t n, unsigned seed, int lo, int hi) {
  std::mt19937 gen(seed);
  std::uniform_int_distribution<int> dist(lo, hi - 1);
  std::vector<int> v(n);
  for (auto& x : v) x = dist(gen);
  return v;
}

OpCheck relative_check(const std::vector<float>& got, const std::vector<float>& ref,
                       double tolerance) {
  return {relative_max_error(got, ref), tolerance, "max|d|/max|ref|"};
}

OpCheck absolute_check(const std::vector<float>& got, const std::vector<float>& ref,
                       double tolerance) {
  return {max_abs_error(got, ref), tolerance, "max|d|"};
}

}  // namespace sigcl::ops
