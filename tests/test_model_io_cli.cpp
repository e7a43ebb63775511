// `sigcl inspect`: the validated model's summary, as text and JSON; a bad model exits 2.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "model_io/model.h"
#include "tests/support.h"
#include "tests/test_model_io_edit.h"

using namespace sigcl;
using Catch::Matchers::Contains;

TEST_CASE("sigcl inspect --json reports the tiny model's config, counts and conv stack",
          "[model_io][cli]") {
  const auto r = test::run_cli("inspect --json '" + test::tiny_model_path() + "'");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.output);
  const auto m = model_io::load_model(test::tiny_model_path());
  CHECK(j["tensor_count"] == m.tensor_count());
  CHECK(j["parameter_count"] == m.parameter_count());
  CHECK(j["file_bytes"] == m.file_bytes);
  CHECK(j["untrained"] == true);
  CHECK(j["vocab_size"] == m.vocab.size());
  CHECK(j["config"]["d_model"] == m.config.d_model);
  CHECK(j["config"]["window"] == m.config.window);
  CHECK(j["config"]["samples_per_frame"] == m.config.samples_per_frame);
  REQUIRE(j["audio_convs"].size() == m.audio_convs.size());
  CHECK(j["audio_convs"][2]["pad"] == m.audio_convs[2].pad);
  CHECK(j["audio_convs"][0]["silu_after"] == true);
  CHECK(j["audio_convs"].back()["silu_after"] == false);
}

TEST_CASE("sigcl inspect prints a text summary", "[model_io][cli]") {
  const auto r = test::run_cli("inspect '" + test::tiny_model_path() + "'");
  REQUIRE(r.exit_code == 0);
  const auto m = model_io::load_model(test::tiny_model_path());
  CHECK_THAT(r.output, Contains("parameters    " + std::to_string(m.parameter_count())));
  CHECK_THAT(r.output, Contains("tensors       " + std::to_string(m.tensor_count())));
  CHECK_THAT(r.output, Contains("untrained     yes"));
  CHECK_THAT(r.output, Contains("#2 8->8 k8 s4 p2\n"));
}

TEST_CASE("sigcl inspect exits 2 with the one-line reason for a bad model", "[model_io][cli]") {
  auto proto = test::read_proto(test::tiny_model_path());
  test::remove_initializer(proto, "time_embed.2.bias");
  const auto path = test::write_proto(proto, test::temp_dir(), "bad.onnx");
  const auto r = test::run_cli("inspect '" + path + "'");
  CHECK(r.exit_code == 2);
  CHECK(r.output ==
        "sigcl: " + path + ": tensor 'time_embed.2.bias' is missing, expected shape [64]\n");
}
