#include <catch2/catch.hpp>
#include <cstdlib>
#include <cstring>

#include "host/io/npz.h"
#include "tests/support.h"
#include "tests/test_io_support.h"

using namespace sigcl;
using namespace sigcl::io;
using sigcl::test::check_input_error;

namespace {

// Offsets of the zip records that describe a member's sizes (local header and central directory).
std::size_t find(const std::string& s, const char* sig, std::size_t from = 0) {
  return s.find(std::string(sig, 4), from);
}

void put32(std::string& s, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s[at + k] = static_cast<char>((v >> (8 * k)) & 0xff);
}

std::uint32_t get32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k)
    v |= static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + k])) << (8 * k);
  return v;
}

// Rewrites the uncompressed size recorded for the (single) member, in both places.
std::string with_declared_size(std::string zip, std::uint32_t size) {
  const std::size_t local = find(zip, "PK\x03\x04"), central = find(zip, "PK\x01\x02");
  REQUIRE(local != std::string::npos);
  REQUIRE(central != std::string::npos);
  put32(zip, local + 22, size);
  put32(zip, central + 24, size);
  return zip;
}

}  // namespace

TEST_CASE("npz: stored and deflated archives round-trip every member", "[io][npz]") {
  NpzWriter w;
  std::vector<float> big(10000);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<float>(i % 17) * 0.25f;
  w.add("poses", NpyArray::from_float32({100, 100}, big));
  w.add("gender", NpyArray::from_string("neutral"));
  w.add("mocap_frame_rate", NpyArray::from_int64({}, {30}));
  for (bool compress : {false, true}) {
    const std::string bytes = w.to_bytes(compress);
    if (compress)
      CHECK(bytes.size() < big.size() * 4 / 4);  // deflate really ran
    else
      CHECK(bytes.size() > big.size() * 4);
    const NpzReader r = NpzReader::from_bytes(bytes, "mem.npz");
    CHECK(r.names() == std::vector<std::string>{"poses", "gender", "mocap_frame_rate"});
    CHECK(r.get("poses").as_float32() == big);
    CHECK(r.get("poses").shape == std::vector<std::size_t>{100, 100});
    CHECK(r.get("gender").as_string() == "neutral");
    CHECK(r.get("mocap_frame_rate").as_scalar() == 30);
  }
  CHECK(w.to_bytes() == w.to_bytes());  // fixed timestamps: identical outputs
}

TEST_CASE("npz: archives written by numpy (savez and savez_compressed) are read", "[io][npz]") {
  for (const char* name : {"stored.npz", "deflated.npz"}) {
    const NpzReader r =
        NpzReader::open(test::source_path(std::string("tests/fixtures/io/") + name));
    CHECK(r.has("f4"));
    CHECK(r.has("fortran"));
    CHECK(r.get("model").as_string() == "smplx2020");
    CHECK(r.get("scalar").as_scalar() == 30);
    const auto f = r.get("fortran").as_float32();
    for (std::size_t i = 0; i < f.size(); ++i) CHECK(f[i] == static_cast<float>(i * 0.5 - 3));
  }
}

TEST_CASE("npz: numpy reads what NpzWriter wrote", "[io][npz]") {
  const std::string path = test::temp_dir() + "/w.npz";
  NpzWriter w;
  w.add("a", NpyArray::from_float32({2, 3}, {0, 1, 2, 3, 4, 5}));
  w.add("s", NpyArray::from_string("smplx2020"));
  w.write(path);
  const auto r = test::run_numpy(
      "d = np.load('" + path +
      "'); assert d['a'].shape == (2, 3) and d['a'].dtype == np.float32 and d['a'][1, 2] == 5; "
      "assert str(d['s']) == 'smplx2020'; print('ok')");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(r.output == "ok\n");
}

TEST_CASE("npz: a member declaring more than the limit is refused before it is inflated",
          "[io][npz]") {
  NpzWriter w;
  w.add("poses", NpyArray::from_float32({1000}, std::vector<float>(1000, 0.0f)));
  const std::string zip = w.to_bytes(true);
  // A zip bomb's declared size: 4 GiB - 1 from ~50 compressed bytes.
  const NpzReader r = NpzReader::from_bytes(with_declared_size(zip, 0xFFFFFFF0u), "bomb.npz");
  check_input_error([&] { r.get("poses"); }, {"bomb.npz: poses", "declares", "limit"});
  // Under the limit but more than deflate can make of the compressed bytes.
  const NpzReader r2 = NpzReader::from_bytes(with_declared_size(zip, 200u << 20), "ratio.npz");
  check_input_error([&] { r2.get("poses"); },
                    {"ratio.npz: poses", "more than deflate can produce"});
}

TEST_CASE("npz: a member inflating past its declared size is refused", "[io][npz]") {
  NpzWriter w;
  w.add("poses", NpyArray::from_float32({1000}, std::vector<float>(1000, 0.0f)));
  const std::string zip = w.to_bytes(true);
  const std::size_t local = find(zip, "PK\x03\x04");
  const std::uint32_t real = get32(zip, local + 22);
  const NpzReader r = NpzReader::from_bytes(with_declared_size(zip, real / 2), "liar.npz");
  check_input_error([&] { r.get("poses"); }, {"liar.npz: poses", "larger than its declared"});
}

TEST_CASE("npz: broken archives and missing members name the file", "[io][npz]") {
  check_input_error([] { NpzReader::from_bytes("", "e.npz"); }, {"e.npz", "empty"});
  check_input_error([] { NpzReader::from_bytes("this is not a zip file at all", "t.npz"); },
                    {"t.npz", "not a valid"});
  NpzWriter w;
  w.add("poses", NpyArray::from_float32({4}, {1, 2, 3, 4}));
  const std::string zip = w.to_bytes(false);
  check_input_error([&] { NpzReader::from_bytes(zip.substr(0, zip.size() / 2), "cut.npz"); },
                    {"cut.npz"});
  const NpzReader r = NpzReader::from_bytes(zip, "m.npz");
  check_input_error([&] { r.get("trans"); }, {"m.npz", "missing array \"trans\"", "poses"});
  // A stored member whose bytes were damaged: its CRC no longer matches.
  std::string damaged = zip;
  const std::size_t data = damaged.find("\x93NUMPY");
  REQUIRE(data != std::string::npos);
  damaged[data + 130] ^= 0x5a;
  const NpzReader rd = NpzReader::from_bytes(damaged, "crc.npz");
  check_input_error([&] { rd.get("poses"); }, {"crc.npz: poses", "corrupt"});
  check_input_error([] { NpzReader::open("/nonexistent/dir/x.npz"); }, {"/nonexistent/dir/x.npz"});
}
