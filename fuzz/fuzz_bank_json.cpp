// bank.json of a gesture bank (GestureBank::parse), in a folder holding a clip, a subfolder and
// a link that leads outside it; then the tag lookup over whatever was accepted.
#include <unistd.h>

#include <filesystem>

#include "fuzz/harness.h"
#include "host/common/error.h"
#include "host/io/gesture_bank.h"

namespace {

const std::string& bank_dir() {
  static const std::string dir = [] {
    const std::string d = sigcl::fuzz::scratch_dir() + "/bank";
    std::filesystem::create_directories(d + "/sub");
    sigcl::fuzz::write_file(d + "/clip.npz", "PK\x05\x06");
    sigcl::fuzz::write_file(d + "/sub/clip.npz", "PK\x05\x06");
    std::filesystem::create_directories(sigcl::fuzz::scratch_dir() + "/outside");
    sigcl::fuzz::write_file(sigcl::fuzz::scratch_dir() + "/outside/clip.npz", "PK\x05\x06");
    ::symlink("../outside/clip.npz", (d + "/escape.npz").c_str());
    ::symlink("../outside", (d + "/escape_dir").c_str());
    return d;
  }();
  return dir;
}

bool inside(const std::string& folder, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path root = fs::canonical(folder), full = fs::weakly_canonical(path);
  auto r = root.begin(), f = full.begin();
  for (; r != root.end(); ++r, ++f)
    if (f == full.end() || *r != *f) return false;
  return true;
}

}  // namespace

SIGCL_FUZZ_TARGET(bank_json) {
  using namespace sigcl;
  const std::string& dir = bank_dir();
  const io::GestureBank bank = io::GestureBank::parse(std::string(bytes), dir);
  fuzz::expect(bank.gestures().size() <= io::kMaxBankGestures, "bank_json",
               "more gestures than the limit");
  for (const auto& g : bank.gestures()) {
    fuzz::expect(inside(dir, g.path), "bank_json", "a gesture file outside the bank folder");
    // Every entry is found by its own id (ids are unique).
    fuzz::expect(&bank.find(g.id, "fuzz") == &g, "bank_json", "find(id) gave another gesture");
    if (g.mask) fuzz::expect(!g.mask->empty(), "bank_json", "an empty manual mask");
  }
  for (const char* query : {"1133 FIST PUNCH", "wave", "0001 right_hand wave"}) {
    try {
      bank.find(query, "fuzz");
    } catch (const InputError&) {
    }
  }
}
