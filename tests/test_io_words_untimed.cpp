// WhisperX JSON: words it could not align (numerals, symbols) come without `start`/`end` and
// are timed from their neighbours (the rule of docs/decisions.md "Word timings").
#include <catch2/catch.hpp>

#include "host/io/words.h"
#include "tests/test_io_support.h"

using namespace sigcl::io;
using sigcl::test::check_input_error;

namespace {

std::vector<Word> whisper(const std::string& words) {
  return parse_whisper_json(R"({"segments": [{"words": [)" + words + "]}]}", "x.json");
}

}  // namespace

TEST_CASE("words: untimed WhisperX words share the gap between their neighbours", "[io][words]") {
  const auto w = whisper(R"({"word": "stop", "start": 1.0, "end": 1.5}, {"word": "1133"},
                           {"word": "%"}, {"word": "car", "start": 2.1, "end": 2.4})");
  REQUIRE(w.size() == 4);
  CHECK(w[1].text == "1133");
  CHECK(w[1].start == Approx(1.5));
  CHECK(w[1].end == Approx(1.8));
  CHECK(w[2].start == Approx(1.8));
  CHECK(w[2].end == 2.1);  // exactly the next word's start: no overlap
  CHECK(w[3].start == 2.1);
}

TEST_CASE("words: untimed words at either end lean on their one neighbour", "[io][words]") {
  const auto head =
      whisper(R"({"word": "3"}, {"word": "2"}, {"word": "go", "start": 0.8, "end": 1})");
  REQUIRE(head.size() == 3);
  CHECK(head[0].start == 0.0);
  CHECK(head[0].end == Approx(0.4));
  CHECK(head[1].start == Approx(0.4));
  CHECK(head[1].end == 0.8);
  const auto tail = whisper(R"({"word": "in", "start": 0.2, "end": 0.5}, {"word": "2024"})");
  REQUIRE(tail.size() == 2);
  CHECK(tail[1].start == 0.5);
  CHECK(tail[1].end == 0.5);
  // Neighbours in another segment count too.
  const auto across = parse_whisper_json(
      R"({"segments": [{"words": [{"word": "a", "start": 0, "end": 1}]}, {"words": [{"word": "7"}]},
                       {"words": [{"word": "b", "start": 2, "end": 3}]}]})",
      "s.json");
  REQUIRE(across.size() == 3);
  CHECK(across[1].start == 1.0);
  CHECK(across[1].end == 2.0);
}

TEST_CASE("words: a file with no timed word, or a half-timed word, is refused", "[io][words]") {
  check_input_error([] { whisper(R"({"word": "12"}, {"word": "34"})"); },
                    {"x.json", "no word has \"start\" and \"end\""});
  check_input_error([] { whisper(R"({"word": "a", "end": 1})"); },
                    {"x.json", "segments[0].words[0]", "missing \"start\""});
  // Interpolated times still go through the order checks: a timed word before its neighbour.
  check_input_error(
      [] {
        whisper(R"({"word": "a", "start": 2, "end": 3}, {"word": "5"},
                                   {"word": "b", "start": 1, "end": 1.5})");
      },
      {"x.json", "out of order"});
}
