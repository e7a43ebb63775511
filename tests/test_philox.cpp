// The noise contract of docs/sampling.md: Philox4x32-10 known answers on host and device, and
// noise keyed by (seed, utterance, window, stream), never by batch position.
#include <catch2/catch.hpp>
#include <cstring>

#include "host/common/error.h"
#include "host/ops/ddim.h"
#include "host/ops/noise.h"
#include "host/ops/philox_host.h"
#include "tests/support.h"

using namespace sigcl;

namespace {

struct Kat {
  ops::PhiloxCounter counter;
  ops::PhiloxKey key;
  ops::PhiloxCounter expected;
};

// Random123's kat_vectors for philox4x32_10 (the first is also in docs/sampling.md).
const std::vector<Kat> kKats = {
    {{0, 0, 0, 0}, {0, 0}, {0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}},
    {{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff},
     {0xffffffff, 0xffffffff},
     {0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}},
    {{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344},
     {0xa4093822, 0x299f31d0},
     {0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}}};

std::uint64_t seed_of(const ops::PhiloxKey& k) { return std::uint64_t(k[1]) << 32 | k[0]; }

std::vector<float> device_noise(const std::vector<int>& windows, const std::vector<int>& utts,
                                std::uint64_t seed, std::uint32_t stream, int n) {
  auto& ctx = test::context();
  const int B = int(windows.size());
  cl::Buffer w = ctx.upload(windows), u = ctx.upload(utts), out = ctx.alloc(std::size_t(B) * n * 4);
  ops::noise_normal(ctx, {seed, stream, &w, &u}, out, B, n);
  return ctx.download<float>(out, std::size_t(B) * n);
}

bool same_bytes(const float* a, const float* b, std::size_t n) {
  return std::memcmp(a, b, n * sizeof(float)) == 0;
}

}  // namespace

TEST_CASE("host Philox4x32-10 matches the Random123 known answers", "[noise]") {
  for (const auto& k : kKats) CHECK(ops::philox4x32_10(k.counter, k.key) == k.expected);
  CHECK(ops::philox_key(0x0123456789abcdefULL) == ops::PhiloxKey{0x89abcdef, 0x01234567});
}

TEST_CASE("device Philox4x32-10 matches the Random123 known answers", "[noise]") {
  for (const auto& k : kKats) {
    // 21 copies: a full group of 16 lanes and a partial one, every lane checked.
    std::vector<std::uint32_t> counters;
    for (int i = 0; i < 21; ++i)
      counters.insert(counters.end(), k.counter.begin(), k.counter.end());
    const auto got = ops::philox_bits(test::context(), counters, seed_of(k.key));
    for (int i = 0; i < 21; ++i)
      CHECK(ops::PhiloxCounter{got[4 * i], got[4 * i + 1], got[4 * i + 2], got[4 * i + 3]} ==
            k.expected);
  }
}

TEST_CASE("a window's noise does not depend on its batch position", "[noise]") {
  const std::uint64_t seed = 0xfeedf00d12345678ULL;
  const int n = 196 * 337;  // ends in a partial group of 64
  // Batch entries 0 and 5 are the same (window 2, utterance 4); the others differ in one id.
  const auto batch = device_noise({2, 2, 1, 3, 2, 2}, {4, 5, 4, 4, 0, 4}, seed, 1, n);
  const auto alone = device_noise({2}, {4}, seed, 1, n);
  CHECK(same_bytes(&batch[0], &batch[5 * std::size_t(n)], n));
  CHECK(same_bytes(&batch[0], alone.data(), n));
  for (int b = 1; b < 5; ++b) {
    INFO("batch entry " << b);
    CHECK_FALSE(same_bytes(&batch[0], &batch[b * std::size_t(n)], n));
  }
  // Another stream or seed gives other numbers.
  CHECK_FALSE(same_bytes(alone.data(), device_noise({2}, {4}, seed, 2, n).data(), n));
  CHECK_FALSE(same_bytes(alone.data(), device_noise({2}, {4}, seed + 1, 1, n).data(), n));
}

TEST_CASE("device noise matches the host mirror and looks standard normal", "[noise]") {
  const int n = 4099;
  const auto got = device_noise({0, 3}, {0, 9}, 42, 0, n);
  std::vector<float> ref(2 * n);
  ops::noise_window(42, 0, 0, 0, ref.data(), n);
  ops::noise_window(42, 9, 3, 0, ref.data() + n, n);
  double err = 0, sum = 0, sq = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    err = std::max(err, double(std::fabs(got[i] - ref[i])));
    sum += got[i];
    sq += double(got[i]) * got[i];
  }
  CHECK(err < 2e-6);
  const double mean = sum / got.size(), var = sq / got.size() - mean * mean;
  CHECK(std::fabs(mean) < 0.05);  // 8198 samples: the standard error is 0.011
  CHECK(std::fabs(var - 1.0) < 0.06);
  CHECK(ops::noise_normal_at(42, 9, 3, 0, 4098) == Approx(ref[n + 4098]).margin(1e-6));
}

TEST_CASE("ddim_step's inline noise is noise_normal's, bit for bit", "[noise][ddim]") {
  auto& ctx = test::context();
  const int B = 3, W = 197, C = 337, n = W * C;
  const std::vector<int> windows = {0, 1, 0}, utts = {2, 2, 5};
  cl::Buffer w = ctx.upload(windows), u = ctx.upload(utts);
  // x_t = x0_hat = 0 leaves x_prev = sigma · z exactly.
  cl::Buffer zeros = ctx.upload(std::vector<float>(std::size_t(B) * n, 0.0f));
  cl::Buffer x_prev = ctx.alloc(std::size_t(B) * n * 4);
  const auto co = ops::ddim_coefficients(0.3, 0.5, 1.0);
  REQUIRE(co.sigma > 0);
  const ops::NoiseKey key{77, 6, &w, &u};
  ops::ddim_step(ctx, zeros, zeros, ops::RowLayout::plain(W), x_prev, B, W, C, co, &key);
  const auto got = ctx.download<float>(x_prev, std::size_t(B) * n);
  auto z = device_noise(windows, utts, 77, 6, n);
  for (auto& v : z) v *= float(co.sigma);
  CHECK(same_bytes(got.data(), z.data(), z.size()));
}

TEST_CASE("DDIM coefficients follow docs/sampling.md", "[ddim]") {
  const auto plain = ops::ddim_coefficients(0.3, 0.5, 0.0);
  CHECK(plain.sigma == 0);
  // Deterministic DDIM: x_prev = sqrt(ab_prev)·x0 + sqrt(1 − ab_prev)·eps.
  const double x_t = 0.7, x0 = -0.2;
  const double eps = (x_t / std::sqrt(0.3) - x0) / std::sqrt(1 / 0.3 - 1);
  CHECK(plain.c_x0 * x0 + plain.c_xt * x_t ==
        Approx(std::sqrt(0.5) * x0 + std::sqrt(0.5) * eps).epsilon(1e-12));
  const auto last = ops::ddim_coefficients(0.9, 1.0, 1.0);  // the final step returns x0_hat
  CHECK(last.sigma == 0);
  CHECK(last.c_x0 == Approx(1.0));
  CHECK(last.c_xt == Approx(0.0).margin(1e-15));
  const auto noisy = ops::ddim_coefficients(0.3, 0.5, 1.0);
  CHECK(noisy.sigma == Approx(std::sqrt(0.5 / 0.7) * std::sqrt(1 - 0.3 / 0.5)));
  CHECK_THROWS_AS(ops::ddim_coefficients(1.0, 0.5, 0.0), InputError);
  CHECK_THROWS_AS(ops::ddim_coefficients(0.3, 0.0, 0.0), InputError);
  CHECK_THROWS_AS(ops::ddim_coefficients(0.3, 0.5, -1.0), InputError);
}
