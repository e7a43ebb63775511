// `sigcl generate` with bank entries that share a clip file, and with a clip that moves too
// little for a computed active-joint mask.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/test_io_support.h"

using namespace sigcl;
namespace fs = std::filesystem;

namespace {

const std::string kRoot = SIGCL_SOURCE_DIR;
const std::string kDemo = kRoot + "/demo";

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

// Runs generate on the demo speech with `bank_json` and `tags_json`, writing dir/OUT.npz.
test::CliResult generate(const std::string& dir, const std::string& bank_json,
                         const std::string& tags_json, const std::string& out = "out",
                         const std::string& extra = "") {
  write_file(dir + "/bank/bank.json", bank_json);
  write_file(dir + "/tags.json", tags_json);
  return test::run_cli("generate --quiet --steps 2 --model " + kRoot + "/tests/data/tiny.onnx" +
                       " --audio " + kDemo + "/speech.wav --words " + kDemo + "/speech.TextGrid" +
                       " --bank " + dir + "/bank --tags " + dir + "/tags.json --out " + dir + "/" +
                       out + ".npz " + extra);
}

}  // namespace

TEST_CASE("bank entries sharing one clip file keep their own names and masks", "[generate][jmi]") {
  const std::string dir = test::temp_dir();
  fs::create_directories(dir + "/bank");
  fs::copy_file(kDemo + "/bank/right_hand_wave.npz", dir + "/bank/wave.npz");
  const auto r = generate(dir, R"({"gestures": [
      {"id": "1", "name": "WAVE RIGHT", "file": "wave.npz", "mask": ["right_elbow"]},
      {"id": "2", "name": "WAVE LEFT", "file": "wave.npz", "mask": ["left_elbow", "left_wrist"]},
      {"id": "3", "name": "WAVE COMPUTED", "file": "wave.npz"}]})",
                          R"([{"gesture": "WAVE RIGHT", "word": 0}, {"gesture": "WAVE LEFT",
      "word": 2}, {"gesture": "WAVE COMPUTED", "word": 4}, {"gesture": "WAVE LEFT", "word": 6}])");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto g = read_json(dir + "/out.json")["gestures"];
  REQUIRE(g.size() == 4);
  CHECK(g[0]["gesture_name"] == "WAVE RIGHT");
  CHECK(g[0]["active_joints"] == nlohmann::json{"right_elbow"});
  CHECK(g[1]["gesture_name"] == "WAVE LEFT");
  CHECK(g[1]["active_joints"] == nlohmann::json({"left_elbow", "left_wrist"}));
  CHECK(g[1]["manual_mask"] == true);
  CHECK(g[2]["manual_mask"] == false);
  CHECK(g[2]["active_joints"].size() > 2);  // the computed mask of the waving clip
  CHECK(g[3]["active_joints"] == g[1]["active_joints"]);
}

TEST_CASE("a clip with an empty computed mask is reported, not silently dropped",
          "[generate][jmi]") {
  const std::string dir = test::temp_dir();
  fs::create_directories(dir + "/bank");
  // 40 frames of one still pose: every joint's variance is 0.
  write_file(dir + "/bank/still.npz", test::clip_npz(40, 30, [](int, int) { return 0.1; }));
  const std::string bank = R"({"gestures": [{"id": "7", "name": "STILL", "file": "still.npz"}]})";
  const std::string tags = R"([{"gesture": "STILL", "word": 0}])";
  const auto r = generate(dir, bank, tags);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Catch::Contains("warning") && Catch::Contains("empty active-joint mask") &&
                           Catch::Contains("\"mask\""));
  const auto g = read_json(dir + "/out.json")["gestures"];
  REQUIRE(g.size() == 1);
  CHECK(g[0]["active_joints"].empty());
  CHECK(g[0]["applied"] == false);
  CHECK(g[0].contains("warning"));

  // all-joints ignores the mask, so the clip is injected and nothing is said.
  const auto all = generate(dir, bank, tags, "all", "--jmi-mode all-joints");
  INFO(all.output);
  REQUIRE(all.exit_code == 0);
  CHECK_THAT(all.output, !Catch::Contains("warning"));
  CHECK(read_json(dir + "/all.json")["gestures"][0]["applied"] == true);
}
