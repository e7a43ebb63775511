// .npy arrays: the header, every dtype conversion, and the writer's round trip.
#include "fuzz/harness.h"
#include "host/common/error.h"
#include "host/io/npy.h"

namespace {

// A conversion may refuse (InputError); it must not do anything else.
template <typename F>
void try_convert(F f) {
  try {
    f();
  } catch (const sigcl::InputError&) {
  }
}

}  // namespace

SIGCL_FUZZ_TARGET(npy) {
  using namespace sigcl;
  const io::NpyArray a = io::parse_npy(bytes, "fuzz.npy");
  fuzz::expect(a.size() <= io::kMaxNpyElements && a.shape.size() <= io::kMaxNpyDims, "npy",
               "limits");
  fuzz::expect(a.bytes.size() == a.size() * a.item_size, "npy",
               "data size disagrees with the shape");
  try_convert([&] { fuzz::expect(a.as_float32().size() == a.size(), "npy", "as_float32 size"); });
  try_convert([&] { fuzz::expect(a.as_float64().size() == a.size(), "npy", "as_float64 size"); });
  try_convert([&] { fuzz::expect(a.as_int64().size() == a.size(), "npy", "as_int64 size"); });
  try_convert([&] { fuzz::expect(a.as_uint64().size() == a.size(), "npy", "as_uint64 size"); });
  try_convert([&] { a.as_string(); });
  try_convert([&] { a.as_scalar(); });
  // What we write, we read back identically.
  const io::NpyArray b = io::parse_npy(io::serialize_npy(a), "round trip");
  fuzz::expect(
      b.dtype == a.dtype && b.item_size == a.item_size && b.shape == a.shape && b.bytes == a.bytes,
      "npy", "serialize_npy → parse_npy changed the array");
}
