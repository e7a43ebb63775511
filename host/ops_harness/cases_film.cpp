// Harness cases for film_concat / token_row: scalar references that write every row of seq.
#include "host/ops/film.h"
#include "host/ops_harness/case_support.h"

namespace sigcl::ops {
namespace {

// seq starts as a sentinel so a case also sees rows the op must leave alone (the token rows for
// film_concat, the frame rows for token_row).
constexpr float kSentinel = -7.25f;

OpCase film_case(int B, int N, int dm, int dc) {
  const int D = dm + dc;
  const std::string shape = "B=" + std::to_string(B) + " N=" + std::to_string(N) +
                            " dm=" + std::to_string(dm) + " dc=" + std::to_string(dc);
  const double rows = double(B) * N;
  const double bytes = (rows * (3.0 * dm + dc + D) + (N + 1.0) * D) * sizeof(float);
  return prepared_case(
      "film_concat", shape, {{"B", B}, {"N", N}, {"dm", dm}, {"dc", dc}}, bytes, 0,
      [=](cl::Context& ctx) {
        const std::size_t R = std::size_t(B) * N, seq_n = std::size_t(B) * (N + 1) * D;
        auto h = random_floats(R * dm, 41), gb = random_floats(R * 2 * dm, 42);
        auto c = random_floats(R * dc, 43), pe = random_floats(std::size_t(N + 1) * D, 44);
        auto bufs = upload_all(ctx, {&h, &gb, &c, &pe});
        bufs->push_back(ctx.upload(std::vector<float>(seq_n, kSentinel)));
        PreparedCase p;
        p.run = [&ctx, bufs, B, N, dm, dc] {
          auto& b = *bufs;
          film_concat(ctx, b[0], b[1], b[2], b[3], b[4], B, N, dm, dc);
        };
        p.check = [=, &ctx] {
          std::vector<float> ref(seq_n, kSentinel);
          for (int b = 0; b < B; ++b)
            for (int n = 0; n < N; ++n) {
              const std::size_t r = std::size_t(b) * N + n;
              float* out = &ref[(std::size_t(b) * (N + 1) + 1 + n) * D];
              const float* pr = &pe[std::size_t(1 + n) * D];
              for (int j = 0; j < dm; ++j)
                out[j] =
                    h[r * dm + j] * (1.0f + gb[r * 2 * dm + j]) + gb[r * 2 * dm + dm + j] + pr[j];
              for (int j = 0; j < dc; ++j) out[dm + j] = c[r * dc + j] + pr[dm + j];
            }
          return relative_check(ctx.download<float>((*bufs)[4], seq_n), ref, 1e-6);
        };
        return p;
      });
}

OpCase token_case(int B, int N, int D, bool shared) {
  const std::string shape = "B=" + std::to_string(B) + " N=" + std::to_string(N) +
                            " D=" + std::to_string(D) + (shared ? " shared-temb" : "");
  const double bytes = ((shared ? 1.0 : B) * D + 2.0 * B * D + D) * sizeof(float);
  return prepared_case(
      "token_row", shape, {{"B", B}, {"N", N}, {"D", D}}, bytes, 0, [=](cl::Context& ctx) {
        const std::size_t seq_n = std::size_t(B) * (N + 1) * D;
        // Shared: a table of 3 timestep rows of which row 2 is used, as the sampler picks one
        // per step.
        const int temb_row = shared ? 2 : 0;
        auto temb = random_floats(std::size_t(shared ? 3 : B) * D, 51);
        auto gproj = random_floats(std::size_t(B) * D, 52),
             pe = random_floats(std::size_t(N + 1) * D, 53);
        auto bufs = upload_all(ctx, {&temb, &gproj, &pe});
        bufs->push_back(ctx.upload(std::vector<float>(seq_n, kSentinel)));
        PreparedCase p;
        p.run = [&ctx, bufs, B, N, D, shared, temb_row] {
          auto& b = *bufs;
          token_row(ctx, b[0], temb_row, shared ? 0 : 1, b[1], b[2], b[3], B, N, D);
        };
        p.check = [=, &ctx] {
          std::vector<float> ref(seq_n, kSentinel);
          for (int b = 0; b < B; ++b)
            for (int j = 0; j < D; ++j)
              ref[std::size_t(b) * (N + 1) * D + j] =
                  temb[std::size_t(shared ? temb_row : b) * D + j] + gproj[std::size_t(b) * D + j] +
                  pe[j];
          return relative_check(ctx.download<float>((*bufs)[3], seq_n), ref, 1e-6);
        };
        return p;
      });
}

}  // namespace

std::vector<OpCase> film_cases() {
  // The paper sizes (dm 384, dc 128) at 8 windows; B·N = 1 and 197; widths that are not
  // multiples of the 16-column chunks.
  return {film_case(1, 1, 384, 128), film_case(1, 197, 384, 128), film_case(3, 197, 5, 3),
          film_case(8, 196, 384, 128)};
}

std::vector<OpCase> token_row_cases() {
  return {token_case(1, 1, 512, false), token_case(64, 196, 512, true),
          token_case(5, 3, 13, false)};
}

}  // namespace sigcl::ops
