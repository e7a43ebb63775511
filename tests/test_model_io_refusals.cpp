// model_io: every malformed model is refused with an InputError whose one line names the file
// and the problem. The bad files are made here from tiny.onnx.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "model_io/model.h"
#include "tests/support.h"
#include "tests/test_model_io_edit.h"

using namespace sigcl;
using Catch::Matchers::Contains;

namespace {

std::string tiny_bytes() {
  std::ifstream in(test::tiny_model_path(), std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A copy of tiny.onnx with its weights in dir/weights.bin, edited by `edit` before writing.
template <typename Edit>
std::string external_model(const std::string& dir, Edit edit) {
  auto proto = test::read_proto(test::tiny_model_path());
  test::move_to_external(proto, dir, "weights.bin");
  edit(test::initializer(proto, "film.0.weight"));
  return test::write_proto(proto, dir, "model.onnx");
}

template <typename Edit>
std::string edited_model(Edit edit) {
  auto proto = test::read_proto(test::tiny_model_path());
  edit(proto);
  return test::write_proto(proto, test::temp_dir(), "bad.onnx");
}

}  // namespace

TEST_CASE("a truncated model file is refused", "[model_io]") {
  const std::string bytes = tiny_bytes();
  const auto path =
      test::write_bytes(bytes.substr(0, bytes.size() / 2), test::temp_dir(), "truncated.onnx");
  CHECK_THAT(test::refusal(path), Contains("not a valid ONNX protobuf"));
}

TEST_CASE("random bytes and an empty file are refused", "[model_io]") {
  std::mt19937 rng(1234);
  std::string bytes(4096, '\0');
  for (auto& b : bytes) b = static_cast<char>(rng());
  const std::string dir = test::temp_dir();
  CHECK_THAT(test::refusal(test::write_bytes(bytes, dir, "random.onnx")),
             Contains("not a valid ONNX protobuf"));
  CHECK_THAT(test::refusal(test::write_bytes("", dir, "empty.onnx")), Contains("empty file"));
  CHECK_THAT(test::refusal(dir + "/missing.onnx"), Contains("cannot open model"));
}

TEST_CASE("a tensor of the wrong dtype is refused, naming it", "[model_io]") {
  const auto int64 = edited_model(
      [](auto& p) { test::initializer(p, "film.0.bias").set_data_type(onnx::TensorProto::INT64); });
  CHECK_THAT(test::refusal(int64),
             Contains("tensor 'film.0.bias' has dtype int64, expected float32"));
  const auto dbl = edited_model([](auto& p) {
    test::initializer(p, "film.0.bias").set_data_type(onnx::TensorProto::DOUBLE);
  });
  CHECK_THAT(test::refusal(dbl), Contains("tensor 'film.0.bias' has dtype DOUBLE"));
}

TEST_CASE("a missing tensor is refused, naming it and its shape", "[model_io]") {
  const auto path =
      edited_model([](auto& p) { test::remove_initializer(p, "encoder.layers.1.linear2.bias"); });
  CHECK_THAT(test::refusal(path),
             Contains("tensor 'encoder.layers.1.linear2.bias' is missing, expected shape [64]"));
  // motion_mean is the buffer torch drops unless the exporter appends it.
  const auto mean = edited_model([](auto& p) { test::remove_initializer(p, "motion_mean"); });
  CHECK_THAT(test::refusal(mean), Contains("tensor 'motion_mean' is missing"));
}

TEST_CASE("a tensor of the wrong shape is refused with both shapes", "[model_io]") {
  const auto path = edited_model([](auto& p) {
    auto& t = test::initializer(p, "film.2.weight");
    t.set_dims(1, 32);
  });
  CHECK_THAT(test::refusal(path),
             Contains("tensor 'film.2.weight' has shape [96, 32], expected [96, 64]"));
  // Data that disagrees with its own dims.
  const auto short_data = edited_model(
      [](auto& p) { test::initializer(p, "global_proj.bias").mutable_raw_data()->resize(8); });
  CHECK_THAT(test::refusal(short_data),
             Contains("tensor 'global_proj.bias' has 8 bytes of raw_data, expected 256"));
  // Dims whose product overflows are refused before any allocation.
  const auto huge = edited_model([](auto& p) {
    auto& t = test::initializer(p, "pe");
    t.set_dims(0, std::numeric_limits<std::int64_t>::max() / 2);
    t.set_dims(1, 1 << 20);
  });
  CHECK_THAT(test::refusal(huge), Contains("tensor 'pe' has shape"));
}

TEST_CASE("missing or inconsistent metadata is refused, naming the key", "[model_io]") {
  const auto missing = edited_model([](auto& p) { test::remove_metadata(p, "signature.d_ff"); });
  CHECK_THAT(test::refusal(missing), Contains("metadata key 'signature.d_ff' is missing"));
  const auto d_model =
      edited_model([](auto& p) { test::set_metadata(p, "signature.d_model", "65"); });
  CHECK_THAT(test::refusal(d_model), Contains("'signature.d_model' is '65', expected 64"));
  const auto text =
      edited_model([](auto& p) { test::set_metadata(p, "signature.n_layers", "2x"); });
  CHECK_THAT(test::refusal(text), Contains("'signature.n_layers' is '2x', expected an integer"));
  const auto vocab = edited_model(
      [](auto& p) { test::set_metadata(p, "signature.vocab", "[\"<pad>\", \"<unk>\"]"); });
  CHECK_THAT(test::refusal(vocab), Contains("metadata key 'signature.vocab'"));
  const auto schedule =
      edited_model([](auto& p) { test::set_metadata(p, "signature.noise_schedule", "linear"); });
  CHECK_THAT(test::refusal(schedule),
             Contains("'signature.noise_schedule' is 'linear', expected 'cosine'"));
}

TEST_CASE("metadata that disagrees with the tensors or the graph is refused", "[model_io]") {
  // n_layers = 1: layer 1's tensors are left over.
  const auto layers =
      edited_model([](auto& p) { test::set_metadata(p, "signature.n_layers", "1"); });
  CHECK_THAT(test::refusal(layers), Contains("tensor 'encoder.layers.1."));
  CHECK_THAT(test::refusal(layers), Contains("not part of the architecture"));
  // The last conv declared with kernel 6 while the graph's Conv node and weight say 8.
  const auto convs = edited_model([](auto& p) {
    test::set_metadata(p, "signature.audio_convs", "[[5,5,0,8],[4,4,0,8],[6,4,2,8]]");
  });
  CHECK_THAT(test::refusal(convs),
             Contains("tensor 'audio_enc.4.weight' has shape [8, 8, 8], expected [8, 8, 6]"));
  // A conv stack that does not map N·S samples to N frames.
  const auto frames = edited_model([](auto& p) {
    test::set_metadata(p, "signature.audio_sample_rate", "3600");
    test::set_metadata(p, "signature.samples_per_frame", "120");
  });
  CHECK_THAT(test::refusal(frames),
             Contains("the audio conv stack maps 240 samples to 3 frames, expected 2"));
}

TEST_CASE("graph inputs and outputs are checked by name, elem type and rank", "[model_io]") {
  const auto type = edited_model([](auto& p) {
    p.mutable_graph()->mutable_input(1)->mutable_type()->mutable_tensor_type()->set_elem_type(
        onnx::TensorProto::INT32);
  });
  CHECK_THAT(test::refusal(type),
             Contains("graph input 'timestep' has elem type INT32, expected INT64"));
  const auto name =
      edited_model([](auto& p) { p.mutable_graph()->mutable_output(0)->set_name("out"); });
  CHECK_THAT(test::refusal(name), Contains("graph output 'x0' is missing"));
  const auto rank = edited_model([](auto& p) {
    p.mutable_graph()
        ->mutable_input(2)
        ->mutable_type()
        ->mutable_tensor_type()
        ->mutable_shape()
        ->add_dim()
        ->set_dim_value(1);
  });
  CHECK_THAT(test::refusal(rank), Contains("graph input 'audio' has rank 3, expected 2"));
}

TEST_CASE("non-finite weights and a non-positive motion_std are refused", "[model_io]") {
  const auto nan = edited_model([](auto& p) {
    const float v = std::numeric_limits<float>::quiet_NaN();
    test::initializer(p, "motion_out.bias")
        .mutable_raw_data()
        ->replace(12, 4, reinterpret_cast<const char*>(&v), 4);
  });
  CHECK_THAT(test::refusal(nan),
             Contains("tensor 'motion_out.bias' holds a non-finite value at index 3"));
  const auto std0 = edited_model([](auto& p) {
    const float v = 0.f;
    test::initializer(p, "motion_std")
        .mutable_raw_data()
        ->replace(0, 4, reinterpret_cast<const char*>(&v), 4);
  });
  CHECK_THAT(test::refusal(std0),
             Contains("tensor 'motion_std' has 0.000000 at index 0, expected > 0"));
}

TEST_CASE("external data outside the model's folder is refused", "[model_io]") {
  namespace fs = std::filesystem;
  const std::string root = test::temp_dir();
  fs::create_directories(root + "/model");
  fs::create_directories(root + "/elsewhere");
  std::ofstream(root + "/elsewhere/w.bin") << std::string(1 << 16, '\0');

  const auto absolute = external_model(root + "/model", [&](auto& t) {
    test::external_entry(t, "location") = root + "/elsewhere/w.bin";
  });
  CHECK_THAT(test::refusal(absolute), Contains("tensor 'film.0.weight': external data '" + root +
                                               "/elsewhere/w.bin' is an absolute path"));

  const auto dotdot = external_model(
      root + "/model", [](auto& t) { test::external_entry(t, "location") = "../elsewhere/w.bin"; });
  CHECK_THAT(test::refusal(dotdot), Contains("external data '../elsewhere/w.bin' uses '..'"));

  fs::create_symlink(root + "/elsewhere/w.bin", root + "/model/link.bin");
  const auto link = external_model(
      root + "/model", [](auto& t) { test::external_entry(t, "location") = "link.bin"; });
  CHECK_THAT(test::refusal(link), Contains("external data 'link.bin' resolves to"));
  CHECK_THAT(test::refusal(link), Contains("outside the model's folder"));

  const auto missing = external_model(
      root + "/model", [](auto& t) { test::external_entry(t, "location") = "nothing.bin"; });
  CHECK_THAT(test::refusal(missing), Contains("external data 'nothing.bin' cannot be opened"));
}

TEST_CASE("external data whose offset or length exceed the file is refused", "[model_io]") {
  const auto offset = external_model(
      test::temp_dir(), [](auto& t) { test::external_entry(t, "offset") = "99999999"; });
  CHECK_THAT(test::refusal(offset), Contains("tensor 'film.0.weight': external data 'weights.bin': "
                                             "offset 99999999 + length 4096 exceeds the file's"));
  const auto length =
      external_model(test::temp_dir(), [](auto& t) { test::external_entry(t, "length") = "8"; });
  CHECK_THAT(test::refusal(length), Contains("has length 8, expected 4096 bytes"));
  const auto negative =
      external_model(test::temp_dir(), [](auto& t) { test::external_entry(t, "offset") = "-4"; });
  CHECK_THAT(test::refusal(negative),
             Contains("external data offset is '-4', expected a non-negative integer"));
}
