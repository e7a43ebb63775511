#include <catch2/catch.hpp>
#include <cmath>

#include "host/io/embedding.h"
#include "host/io/npy.h"
#include "tests/support.h"
#include "tests/test_io_support.h"

using namespace sigcl;
using namespace sigcl::io;
using sigcl::test::check_input_error;

TEST_CASE("embedding: a [d] or [1, d] float array is read", "[io][embedding]") {
  std::vector<float> v(512);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(i) / 512;
  CHECK(parse_global_embedding(serialize_npy(NpyArray::from_float32({512}, v)), "e.npy", 512) == v);
  CHECK(parse_global_embedding(serialize_npy(NpyArray::from_float32({1, 512}, v)), "e.npy", 512) ==
        v);
  const std::string path = test::temp_dir() + "/g.npy";
  save_npy(path, NpyArray::from_float64({512}, std::vector<double>(v.begin(), v.end())));
  CHECK(load_global_embedding(path, 512) == v);
}

TEST_CASE("embedding: wrong length, dtype, NaN or a missing file is refused naming the file",
          "[io][embedding]") {
  check_input_error(
      [] {
        parse_global_embedding(
            serialize_npy(NpyArray::from_float32({768}, std::vector<float>(768))), "clip.npy", 512);
      },
      {"clip.npy", "[512]", "[768]"});
  check_input_error(
      [] {
        parse_global_embedding(
            serialize_npy(NpyArray::from_float32({2, 512}, std::vector<float>(1024))), "two.npy",
            512);
      },
      {"two.npy", "[2, 512]"});
  check_input_error(
      [] {
        parse_global_embedding(serialize_npy(NpyArray::from_int64({4}, {1, 2, 3, 4})), "int.npy",
                               4);
      },
      {"int.npy", "float"});
  std::vector<float> nan(4, 0.0f);
  nan[2] = NAN;
  check_input_error(
      [&] {
        parse_global_embedding(serialize_npy(NpyArray::from_float32({4}, nan)), "nan.npy", 4);
      },
      {"nan.npy", "value 2", "finite"});
  std::vector<double> huge(4, 1e300);  // finite in f8, infinite as f4
  check_input_error(
      [&] {
        parse_global_embedding(serialize_npy(NpyArray::from_float64({4}, huge)), "big.npy", 4);
      },
      {"big.npy", "finite"});
  check_input_error([] { parse_global_embedding("", "empty.npy", 4); }, {"empty.npy"});
  const std::string good = serialize_npy(NpyArray::from_float32({4}, {1, 2, 3, 4}));
  check_input_error([&] { parse_global_embedding(good.substr(0, good.size() - 3), "cut.npy", 4); },
                    {"cut.npy", "truncated"});
  check_input_error([] { load_global_embedding("/nonexistent/e.npy", 4); },
                    {"/nonexistent/e.npy", "No such file"});
}
