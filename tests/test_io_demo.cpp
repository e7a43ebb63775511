#include <catch2/catch.hpp>
#include <filesystem>

#include "host/io/audio.h"
#include "host/io/gesture_bank.h"
#include "host/io/tags.h"
#include "host/io/words.h"
#include "host/jmi/active_mask.h"
#include "tests/test_io_support.h"

using namespace sigcl;
using namespace sigcl::io;

TEST_CASE("demo assets load through the library and agree with each other", "[io][demo]") {
  const std::string demo = test::source_path("demo");
  std::uintmax_t total = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(demo))
    if (e.is_regular_file()) total += e.file_size();
  CHECK(total < 1000000);

  const Audio audio = load_audio(demo + "/speech.wav", 24000);
  CHECK(audio.source_rate != 24000);  // the demo exercises resampling
  const double seconds = static_cast<double>(audio.samples.size()) / 24000;
  CHECK(seconds > 2);

  const auto words = load_words(demo + "/speech.TextGrid");
  REQUIRE(words.size() >= 5);
  CHECK(words.back().end <= seconds + 1e-3);
  CHECK(words[0].text == "hello");

  const GestureBank bank = GestureBank::load(demo + "/bank");
  REQUIRE(bank.gestures().size() == 1);
  const auto json_tags = load_tags(demo + "/tags.json", words);
  const auto inline_tags = load_tags(demo + "/tagged_transcript.txt", words);
  REQUIRE(json_tags.size() == 1);
  REQUIRE(inline_tags.size() == 1);
  CHECK(json_tags[0].word == inline_tags[0].word);
  const Gesture& g = bank.find(json_tags[0].gesture, json_tags[0].where);
  CHECK(&g == &bank.find(inline_tags[0].gesture, inline_tags[0].where));

  const MotionClip clip = bank.load_clip(g);
  CHECK(clip.source_fps != 30);  // and clip resampling
  const auto mask = jmi::compute_active_mask(clip.rot6d, clip.n_frames);
  CHECK(mask.active[motion::joint_index("right_elbow")]);
  CHECK(mask.active[motion::joint_index("right_shoulder")]);
  CHECK(!mask.active[motion::joint_index("left_elbow")]);
  CHECK(!mask.active[motion::joint_index("spine1")]);  // the sway stays under v_min
}
