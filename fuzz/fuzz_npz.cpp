// .npz archives (zip + npy): the central directory, declared vs. compressed sizes, inflation,
// every member, and the writer's round trip.
#include "fuzz/harness.h"
#include "host/common/error.h"
#include "host/io/npz.h"

SIGCL_FUZZ_TARGET(npz) {
  using namespace sigcl;
  const io::NpzReader r = io::NpzReader::from_bytes(std::string(bytes), "fuzz.npz");
  fuzz::expect(r.names().size() <= io::kMaxNpzMembers, "npz", "more members than kMaxNpzMembers");
  io::NpzWriter w;
  bool all_read = true;
  for (const auto& name : r.names()) {
    try {
      io::NpyArray a = r.get(name);
      fuzz::expect(a.bytes.size() <= io::kMaxNpzMemberBytes, "npz",
                   "member above kMaxNpzMemberBytes");
      w.add(name, std::move(a));
    } catch (const InputError&) {
      all_read = false;
    }
  }
  if (!all_read || r.names().empty()) return;
  for (bool compress : {false, true}) {
    const io::NpzReader back = io::NpzReader::from_bytes(w.to_bytes(compress), "round trip");
    fuzz::expect(back.names().size() == r.names().size(), "npz",
                 "round trip changed the member count");
    for (const auto& name : r.names()) {
      const io::NpyArray a = r.get(name), b = back.get(name);
      fuzz::expect(a.dtype == b.dtype && a.shape == b.shape && a.bytes == b.bytes, "npz",
                   "NpzWriter → NpzReader changed a member");
    }
  }
}
