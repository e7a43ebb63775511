// Harness cases for copy_window_rows / concat_cols: scalar references over the index maps.
#include "host/ops/slices.h"
#include "host/ops_harness/case_support.h"

namespace sigcl::ops {
namespace {

constexpr float kSentinel = 9.75f;

// Strip (with_token → plain) or insert (plain → with_token) the token rows of B windows.
OpCase window_case(int B, int N, int C, bool strip) {
  const std::string shape = "B=" + std::to_string(B) + " N=" + std::to_string(N) +
                            " C=" + std::to_string(C) + (strip ? " strip-token" : " insert-token");
  const RowLayout src_l = strip ? RowLayout::with_token(N) : RowLayout::plain(N);
  const RowLayout dst_l = strip ? RowLayout::plain(N) : RowLayout::with_token(N);
  return prepared_case(
      "copy_window_rows", shape, {{"B", B}, {"N", N}, {"C", C}}, 2.0 * B * N * C * sizeof(float), 0,
      [=](cl::Context& ctx) {
        const std::size_t src_n = std::size_t(src_l.rows(B)) * C,
                          dst_n = std::size_t(dst_l.rows(B)) * C;
        auto src = random_floats(src_n, 71);
        const std::vector<float> dst(dst_n, kSentinel);
        auto bufs = upload_all(ctx, {&src, &dst});
        PreparedCase p;
        p.run = [&ctx, bufs, src_l, dst_l, B, N, C] {
          auto& b = *bufs;
          copy_window_rows(ctx, {b[0], 0, C, src_l}, {b[1], 0, C, dst_l}, B, N, C);
        };
        p.check = [=, &ctx] {
          std::vector<float> ref(dst_n, kSentinel);
          for (int b = 0; b < B; ++b)
            for (int n = 0; n < N; ++n)
              for (int j = 0; j < C; ++j)
                ref[(std::size_t(b) * dst_l.rows_per_window + dst_l.row_offset + n) * C + j] =
                    src[(std::size_t(b) * src_l.rows_per_window + src_l.row_offset + n) * C + j];
          return absolute_check(ctx.download<float>((*bufs)[1], dst_n), ref, 0);
        };
        return p;
      });
}

OpCase concat_case(int rows, int da, int ds) {
  const std::string shape =
      "rows=" + std::to_string(rows) + " da=" + std::to_string(da) + " ds=" + std::to_string(ds);
  return prepared_case("concat_cols", shape, {{"rows", rows}, {"da", da}, {"ds", ds}},
                       2.0 * rows * (da + ds) * sizeof(float), 0, [=](cl::Context& ctx) {
                         auto a = random_floats(std::size_t(rows) * da, 72),
                              s = random_floats(std::size_t(rows) * ds, 73);
                         auto bufs = upload_all(ctx, {&a, &s});
                         add_output(ctx, bufs, false, 0, std::size_t(rows) * (da + ds));
                         PreparedCase p;
                         p.run = [&ctx, bufs, rows, da, ds] {
                           auto& b = *bufs;
                           concat_cols(ctx, b[0], da, b[1], ds, b[2], rows);
                         };
                         p.check = [=, &ctx] {
                           std::vector<float> ref;
                           for (int r = 0; r < rows; ++r) {
                             ref.insert(ref.end(), a.begin() + std::size_t(r) * da,
                                        a.begin() + std::size_t(r + 1) * da);
                             ref.insert(ref.end(), s.begin() + std::size_t(r) * ds,
                                        s.begin() + std::size_t(r + 1) * ds);
                           }
                           return absolute_check(ctx.download<float>((*bufs)[2], ref.size()), ref,
                                                 0);
                         };
                         return p;
                       });
}

}  // namespace

std::vector<OpCase> slices_cases() {
  return {window_case(1, 1, 337, true),  window_case(8, 196, 337, true),
          window_case(3, 197, 5, false), window_case(8, 196, 512, false),
          concat_case(1, 64, 64),        concat_case(1579, 64, 64),
          concat_case(197, 3, 5)};
}

}  // namespace sigcl::ops
