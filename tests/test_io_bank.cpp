#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "host/io/gesture_bank.h"
#include "host/io/npz.h"
#include "host/io/smplx_clip.h"
#include "host/motion/rotation.h"
#include "tests/support.h"
#include "tests/test_io_support.h"

using namespace sigcl;
using namespace sigcl::io;
using sigcl::test::check_input_error;

namespace {

// Right elbow (joint 19) swinging about Z; everything else still.
double elbow_swing(int t, int c) { return c == 3 * 19 + 2 ? 0.8 * std::sin(t * 0.2) : 0.0; }

std::string make_bank(const std::string& json) {
  const std::string dir = test::temp_dir();
  test::write_text(dir + "/punch.npz", test::clip_npz(120, 60, elbow_swing));
  test::write_text(dir + "/shoot.npz", test::clip_npz(30, 30, elbow_swing, 165, "mocap_framerate"));
  test::write_text(dir + "/bank.json", json);
  return dir;
}

const char* kBank = R"({"gestures": [
  {"id": "1133", "name": "FIST PUNCH", "file": "punch.npz"},
  {"id": 121, "name": "TEMPLE SHOOT", "file": "shoot.npz", "mask": ["right_shoulder", "right_elbow"]}]})";

}  // namespace

TEST_CASE("bank: gestures load and clips are resampled to 30 FPS rot6d", "[io][bank]") {
  const GestureBank bank = GestureBank::load(make_bank(kBank));
  REQUIRE(bank.gestures().size() == 2);
  CHECK(bank.gestures()[1].id == "121");
  CHECK(!bank.gestures()[0].mask);
  CHECK(*bank.gestures()[1].mask == std::vector<int>{17, 19});
  const MotionClip punch = bank.load_clip(bank.gestures()[0]);
  CHECK(punch.source_fps == 60);
  CHECK(punch.source_frames == 120);
  CHECK(punch.n_frames == 60);  // 119/60 s at 30 FPS: frames 0..59
  REQUIRE(punch.rot6d.size() == 60u * 330);
  // 60 -> 30 FPS keeps every other frame: frame i is source frame 2i.
  for (int i = 0; i < punch.n_frames; ++i) {
    const motion::Mat3 r = motion::axis_angle_to_matrix({0, 0, elbow_swing(2 * i, 3 * 19 + 2)});
    for (int c = 0; c < 6; ++c)
      CHECK(punch.rot6d[static_cast<std::size_t>(i) * 330 + 6 * 19 + c] ==
            Approx(r[c]).margin(1e-6));
    CHECK(punch.rot6d[static_cast<std::size_t>(i) * 330 + 0] == Approx(1.0));  // pelvis identity
  }
  const MotionClip shoot = bank.load_clip(bank.gestures()[1]);  // AMASS key, already 30 FPS
  CHECK(shoot.n_frames == 30);
  CHECK(shoot.source_fps == 30);
}

TEST_CASE("bank: tags find gestures by id or name, case- and underscore-insensitively",
          "[io][bank]") {
  const GestureBank bank = GestureBank::load(make_bank(kBank));
  CHECK(bank.find("1133", "t").name == "FIST PUNCH");
  CHECK(bank.find("fist punch", "t").id == "1133");
  CHECK(bank.find("FIST_PUNCH", "t").id == "1133");
  CHECK(bank.find("1133 FIST PUNCH", "t").id == "1133");  // the paper's inline form
  CHECK(bank.find("121 TEMPLE 'SHOOT'", "t").id == "121");
  CHECK(bank.find("1133 FISTS PUNCHING", "t").id == "1133");  // the id decides
  check_input_error(
      [&] { bank.find("FIST PUCH", "tags.json: [0]"); },
      {"tags.json: [0]", "unknown gesture \"FIST PUCH\"", "closest: \"1133 FIST PUNCH\""});
}

TEST_CASE("bank: a clip with the wrong pose width is refused naming file, field and widths",
          "[io][bank]") {
  const std::string dir = test::temp_dir();
  test::write_text(dir + "/smplh.npz", test::clip_npz(10, 30, elbow_swing, 156));
  check_input_error([&] { load_smplx_clip(dir + "/smplh.npz"); },
                    {"smplh.npz: poses", "165", "156", "SMPL-H"});
}

TEST_CASE("bank: bad clips are refused naming the file and the field", "[io][bank]") {
  check_input_error(
      [] { parse_smplx_clip(test::clip_npz(10, 30, elbow_swing, 165, ""), "norate.npz"); },
      {"norate.npz", "mocap_frame_rate", "mocap_framerate"});
  check_input_error([] { parse_smplx_clip(test::clip_npz(10, -5, elbow_swing), "neg.npz"); },
                    {"neg.npz: mocap_frame_rate", "frame rate"});
  check_input_error(
      [] {
        parse_smplx_clip(
            test::clip_npz(10, 30, [](int t, int c) { return t == 4 && c == 7 ? NAN : 0.0; }),
            "nan.npz");
      },
      {"nan.npz: poses", "frame 4", "column 7"});
  check_input_error(
      [] {
        parse_smplx_clip(test::clip_npz(10, 30, [](int, int c) { return c == 0 ? INFINITY : 0.0; }),
                         "inf.npz");
      },
      {"inf.npz: poses", "non-finite"});
  check_input_error([] { parse_smplx_clip(test::clip_npz(0, 30, elbow_swing), "empty.npz"); },
                    {"empty.npz: poses", "at least one frame"});
  check_input_error([] { parse_smplx_clip(test::clip_npz(700, 1, elbow_swing), "long.npz"); },
                    {"long.npz: poses", "longer than"});
  check_input_error([] { parse_smplx_clip("", "zero.npz"); }, {"zero.npz", "empty"});
  check_input_error([] { parse_smplx_clip("garbage", "g.npz"); }, {"g.npz", "not a valid"});
  const std::string good = test::clip_npz(10, 30, elbow_swing);
  check_input_error([&] { parse_smplx_clip(good.substr(0, good.size() - 40), "cut.npz"); },
                    {"cut.npz"});
  NpzWriter w;
  w.add("poses", NpyArray::from_float32({4, 165}, std::vector<float>(660, 0.0f)));
  w.add("trans", NpyArray::from_float32({3, 3}, std::vector<float>(9, 0.0f)));
  w.add("mocap_frame_rate", NpyArray::from_int64({}, {30}));
  check_input_error([&] { parse_smplx_clip(w.to_bytes(), "trans.npz"); },
                    {"trans.npz: trans", "4 frames"});
  check_input_error([] { load_smplx_clip("/nonexistent/clip.npz"); },
                    {"/nonexistent/clip.npz", "No such file"});
}

TEST_CASE("bank: malformed bank.json is refused naming the file and the entry", "[io][bank]") {
  check_input_error([] { GestureBank::load("/nonexistent/bank"); },
                    {"/nonexistent/bank", "gesture bank folder"});
  const std::string empty_dir = test::temp_dir();
  check_input_error([&] { GestureBank::load(empty_dir); }, {"bank.json", "No such file"});
  auto bank_error = [](const std::string& json, const std::vector<std::string>& parts) {
    const std::string dir = make_bank(json);
    check_input_error([&] { GestureBank::load(dir); }, parts);
  };
  bank_error("", {"bank.json", "invalid JSON"});
  bank_error("[]", {"bank.json", "expected an object"});
  bank_error(R"({"gestures": [{"id": "1", "file": "punch.npz"}]})",
             {"bank.json", "gestures[0]", "missing \"name\""});
  bank_error(
      R"({"gestures": [{"id": "1", "name": "A", "file": "punch.npz", "mask": ["right_elbw"]}]})",
      {"bank.json", "gestures[0].mask", "unknown joint \"right_elbw\"", "right_elbow"});
  bank_error(
      R"({"gestures": [{"id": "1", "name": "A", "file": "punch.npz"}, {"id": "1", "name": "B", "file": "punch.npz"}]})",
      {"bank.json", "gestures[1]", "appears twice"});
  bank_error(R"({"gestures": [{"id": "1", "name": "A", "file": "../punch.npz"}]})",
             {"bank.json", "gestures[0].file", "leaves the bank"});
  bank_error(R"({"gestures": [{"id": "1", "name": "A", "file": "/etc/passwd"}]})",
             {"bank.json", "gestures[0].file", "relative"});
}

TEST_CASE("bank: a link leading outside the bank folder is refused", "[io][bank]") {
  const std::string outside = test::temp_dir();
  test::write_text(outside + "/secret.npz", test::clip_npz(10, 30, elbow_swing));
  const std::string dir =
      make_bank(R"({"gestures": [{"id": "1", "name": "A", "file": "link.npz"}]})");
  REQUIRE(symlink((outside + "/secret.npz").c_str(), (dir + "/link.npz").c_str()) == 0);
  check_input_error([&] { GestureBank::load(dir); },
                    {"gestures[0].file", "outside the bank folder"});
  // A link inside the folder is fine.
  const std::string ok = make_bank(R"({"gestures": [{"id": "1", "name": "A", "file": "in.npz"}]})");
  REQUIRE(symlink((ok + "/punch.npz").c_str(), (ok + "/in.npz").c_str()) == 0);
  CHECK(GestureBank::load(ok + "/").gestures().size() == 1);
}
