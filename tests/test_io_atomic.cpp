#include <sys/resource.h>

#include <catch2/catch.hpp>
#include <csignal>

#include "host/common/error.h"
#include "host/io/atomic_file.h"
#include "tests/support.h"
#include "tests/test_io_support.h"

using namespace sigcl;

TEST_CASE("atomic write: the file appears whole, with no temporary left", "[io][atomic]") {
  const std::string dir = test::temp_dir();
  io::write_file_atomic(dir + "/out.txt", std::string("first"));
  io::write_file_atomic(dir + "/out.txt", std::string("second"));
  CHECK(test::read_bytes(dir + "/out.txt") == "second");
  CHECK(test::list_dir(dir) == std::vector<std::string>{"out.txt"});
}

TEST_CASE("atomic write: a producer that throws creates nothing and keeps the old file",
          "[io][atomic]") {
  const std::string dir = test::temp_dir();
  io::write_file_atomic(dir + "/keep.txt", std::string("old"));
  CHECK_THROWS_AS(io::write_file_atomic(dir + "/keep.txt",
                                        [](std::ostream& out) {
                                          out << "half";
                                          throw std::runtime_error("produce failed");
                                        }),
                  std::runtime_error);
  CHECK(test::read_bytes(dir + "/keep.txt") == "old");
  CHECK(test::list_dir(dir) == std::vector<std::string>{"keep.txt"});
}

TEST_CASE("atomic write: a write that fails half-way removes its temporary file", "[io][atomic]") {
  const std::string dir = test::temp_dir();
  io::write_file_atomic(dir + "/keep.txt", std::string("old"));
  // A file-size limit makes write() fail with EFBIG after 4 KiB, as a full disk would.
  rlimit saved{};
  REQUIRE(getrlimit(RLIMIT_FSIZE, &saved) == 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 4096;
  REQUIRE(setrlimit(RLIMIT_FSIZE, &small) == 0);
  bool threw_runtime = false;
  try {
    io::write_file_atomic(dir + "/keep.txt", std::string(100000, 'x'));
    io::write_file_atomic(dir + "/new.txt", std::string(100000, 'x'));
  } catch (const RuntimeError& e) {
    threw_runtime = std::string(e.what()).find("keep.txt: write failed") != std::string::npos;
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  CHECK(threw_runtime);
  CHECK(test::read_bytes(dir + "/keep.txt") == "old");
  CHECK(test::list_dir(dir) == std::vector<std::string>{"keep.txt"});
}

TEST_CASE("atomic write: a missing folder or a folder as target is the user's error",
          "[io][atomic]") {
  const std::string dir = test::temp_dir();
  test::check_input_error(
      [&] { io::write_file_atomic(dir + "/no/such/dir/x.npz", std::string("x")); },
      {"x.npz", "cannot write", "No such file"});
  test::check_input_error([&] { io::write_file_atomic(dir, std::string("x")); },
                          {dir, "is a folder"});
  CHECK(test::list_dir(dir).empty());
}
