// The optional global embedding .npy [d_global].
#include <cmath>

#include "fuzz/harness.h"
#include "host/io/embedding.h"

SIGCL_FUZZ_TARGET(embedding) {
  constexpr std::size_t kDGlobal = 16;  // the tiny model's d_global
  const auto v = sigcl::io::parse_global_embedding(bytes, "fuzz.npy", kDGlobal);
  sigcl::fuzz::expect(v.size() == kDGlobal, "embedding", "another length than d_global");
  for (float x : v)
    sigcl::fuzz::expect(std::isfinite(x), "embedding", "a non-finite value was accepted");
}
