// The attention op's argument checks (its numbers are checked by the harness table).
#include <catch2/catch.hpp>

#include "host/common/error.h"
#include "host/ops/attention.h"
#include "tests/support.h"

using namespace sigcl;

TEST_CASE("attention refuses bad shapes and views", "[attention]") {
  auto& ctx = test::context();
  const int B = 2, L = 9, H = 2, hd = 16, D = H * hd;
  cl::Buffer qkv = ctx.alloc(B * L * 3 * D * sizeof(float));
  cl::Buffer out = ctx.alloc(B * L * D * sizeof(float));
  ops::AttentionArgs a;
  a.windows = B;
  a.tokens = L;
  a.heads = H;
  a.head_dim = hd;
  a.qkv = {&qkv};
  a.out = {&out};
  ctx.fill_zero(qkv);
  ops::attention(ctx, a);  // fits exactly
  ctx.finish();

  auto bad = a;
  bad.windows = 3;  // one window more than the buffers hold
  CHECK_THROWS_WITH(ops::attention(ctx, bad),
                    Catch::Contains("qkv") && Catch::Contains("overruns"));
  bad = a;
  bad.head_dim = 8;
  bad.heads = 40;  // D = 320 > what qkv holds
  CHECK_THROWS_AS(ops::attention(ctx, bad), InputError);
  bad = a;
  bad.head_dim = ops::kAttentionMaxHeadDim + 16;
  CHECK_THROWS_WITH(ops::attention(ctx, bad), Catch::Contains("head_dim"));
  bad = a;
  bad.out = {&qkv};
  CHECK_THROWS_WITH(ops::attention(ctx, bad), Catch::Contains("alias"));
  bad = a;
  bad.out.ld = D - 1;
  CHECK_THROWS_WITH(ops::attention(ctx, bad), Catch::Contains("ld"));
  bad = a;
  bad.tokens = 0;
  CHECK_THROWS_AS(ops::attention(ctx, bad), InputError);
}
