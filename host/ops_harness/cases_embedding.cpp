// Harness cases for embedding / gather_rows: a scalar reference row by row.
#include "host/ops/embedding.h"
#include "host/ops_harness/case_support.h"

namespace sigcl::ops {
namespace {

constexpr float kSentinel = -3.5f;

// ids_offset > 0 reads a slice of a longer id list (the sampler's K timesteps); out_ld > D
// writes a column slice at out_offset (s into c = [a; s]). Some ids are out of range on
// purpose: they must give zero rows.
OpCase make_case(const std::string& op, int V, int D, int n, int ids_offset, int out_offset,
                 int out_ld) {
  const std::string shape = "V=" + std::to_string(V) + " D=" + std::to_string(D) +
                            " n=" + std::to_string(n) +
                            (ids_offset ? " ids_offset=" + std::to_string(ids_offset) : "") +
                            (out_ld != D ? " out_ld=" + std::to_string(out_ld) : "");
  return prepared_case(
      op, shape, {{"V", V}, {"D", D}, {"n", n}}, 2.0 * n * D * sizeof(float), 0,
      [=](cl::Context& ctx) {
        auto table = random_floats(std::size_t(V) * D, 61);
        auto ids = random_ints(std::size_t(ids_offset) + n, 62, -2, V + 2);
        const std::size_t out_n = std::size_t(out_offset) + std::size_t(n - 1) * out_ld + D;
        auto bufs = device_buffers();
        bufs->push_back(ctx.upload(table));
        bufs->push_back(ctx.upload(ids));
        bufs->push_back(ctx.upload(std::vector<float>(out_n, kSentinel)));
        PreparedCase p;
        p.run = [&ctx, bufs, op, V, D, n, ids_offset, out_offset, out_ld] {
          auto& b = *bufs;
          if (op == "embedding")
            embedding(ctx, b[0], V, D, b[1], n, b[2], out_offset, out_ld);
          else
            gather_rows(ctx, b[0], V, D, b[1], ids_offset, n, b[2], out_offset, out_ld);
        };
        p.check = [=, &ctx] {
          std::vector<float> ref(out_n, kSentinel);
          for (int i = 0; i < n; ++i) {
            const int id = ids[ids_offset + i];
            for (int j = 0; j < D; ++j)
              ref[out_offset + std::size_t(i) * out_ld + j] =
                  id >= 0 && id < V ? table[std::size_t(id) * D + j] : 0.0f;
          }
          return absolute_check(ctx.download<float>((*bufs)[2], out_n), ref, 0);
        };
        return p;
      });
}

}  // namespace

std::vector<OpCase> embedding_cases() {
  // Text tokens of 8 windows into the d_text slice of c [B·N, 128]; B·N = 1 and 1579.
  return {make_case("embedding", 5000, 64, 1, 0, 0, 64),
          make_case("embedding", 5000, 64, 1579, 0, 64, 128),
          make_case("embedding", 5000, 64, 1568, 0, 64, 128)};
}

std::vector<OpCase> gather_rows_cases() {
  // pe[timestep] rows: one timestep out of the sampler's list, and a batch of them.
  return {make_case("gather_rows", 1000, 512, 1, 37, 0, 512),
          make_case("gather_rows", 1000, 512, 197, 3, 5, 515)};
}

}  // namespace sigcl::ops
