#include <catch2/catch.hpp>
#include <sstream>

#include "host/io/tags.h"
#include "tests/support.h"
#include "tests/test_io_support.h"

using namespace sigcl;
using namespace sigcl::io;
using sigcl::test::check_input_error;

namespace {

// Timed words from a sentence, 0.4 s each.
std::vector<Word> timed(const std::string& sentence) {
  std::vector<Word> w;
  std::istringstream in(sentence);
  std::string s;
  for (double t = 0; in >> s; t += 0.4) w.push_back({s, t, t + 0.4});
  return w;
}

}  // namespace

TEST_CASE("tags: JSON tags by word index or by time", "[io][tags]") {
  const auto tags =
      parse_tags_json(R"([{"gesture": "FIST PUNCH", "word": 3}, {"gesture": 1133, "time": 1.25},
                                        {"gesture": "0121", "word": 0}])",
                      "tags.json", 5);
  REQUIRE(tags.size() == 3);
  CHECK(tags[0].gesture == "FIST PUNCH");
  CHECK(tags[0].word == std::optional<std::size_t>(3));
  CHECK(!tags[0].time);
  CHECK(tags[1].gesture == "1133");
  CHECK(tags[1].time == std::optional<double>(1.25));
  CHECK(tags[2].gesture == "0121");  // ids with leading zeros stay as written when quoted
  CHECK(tags[1].where == "tags.json: [1]");
  const auto wrapped = parse_tags_json(R"({"tags": [{"gesture": "x", "word": 0}]})", "t.json", 1);
  CHECK(wrapped.size() == 1);
}

TEST_CASE("tags: bad JSON tags are refused naming the file and the entry", "[io][tags]") {
  check_input_error([] { parse_tags_json(R"([{"gesture": "x", "word": 40}])", "tags.json", 40); },
                    {"tags.json", "[0].word", "word index 40 is beyond the transcript (40 words"});
  check_input_error([] { parse_tags_json(R"([{"gesture": "x", "word": -1}])", "tags.json", 4); },
                    {"tags.json", "negative"});
  check_input_error([] { parse_tags_json(R"([{"gesture": "x", "word": 1.5}])", "tags.json", 4); },
                    {"tags.json", "[0].word", "integer"});
  check_input_error(
      [] { parse_tags_json(R"([{"gesture": "x", "word": 1, "time": 2}])", "tags.json", 4); },
      {"tags.json", "[0]", "exactly one"});
  check_input_error([] { parse_tags_json(R"([{"gesture": "x"}])", "tags.json", 4); },
                    {"tags.json", "exactly one"});
  check_input_error([] { parse_tags_json(R"([{"word": 1}])", "tags.json", 4); },
                    {"tags.json", "[0]", "missing \"gesture\""});
  check_input_error([] { parse_tags_json(R"([{"gesture": "x", "time": -0.5}])", "tags.json", 4); },
                    {"tags.json", "[0].time", "negative"});
  check_input_error([] { parse_tags_json(R"([{"gesture": "", "time": 1}])", "tags.json", 4); },
                    {"tags.json", "[0].gesture"});
  check_input_error([] { parse_tags_json(R"({"gesture": "x", "time": 1})", "tags.json", 4); },
                    {"tags.json", "expected an array"});
  check_input_error([] { parse_tags_json(R"([{"gesture": "x", "time": 1},])", "tags.json", 4); },
                    {"tags.json", "invalid JSON"});
  check_input_error([] { parse_tags("", "tags.json", {}); }, {"tags.json", "empty"});
  check_input_error([] { parse_tags(R"([{"gesture": "x", "wo)", "cut.json", {}); },
                    {"cut.json", "invalid JSON", "line 1"});
  check_input_error([] { load_tags("/nonexistent/tags.json", {}); },
                    {"/nonexistent/tags.json", "No such file"});
}

TEST_CASE("tags: an inline tag applies to the word before it", "[io][tags]") {
  const auto words = timed("and made me stop my car they shook the car");
  const auto tags = parse_tagged_transcript(
      "and made me stop (1133 FIST PUNCH) my car they shook (0221 FACE  BARRIER) the car", "t.txt",
      words);
  REQUIRE(tags.size() == 2);
  CHECK(tags[0].gesture == "1133 FIST PUNCH");
  CHECK(tags[0].word == std::optional<std::size_t>(3));  // "stop"
  CHECK(tags[1].gesture == "0221 FACE BARRIER");
  CHECK(tags[1].word == std::optional<std::size_t>(7));  // "shook"
  CHECK(tags[0].where == "t.txt: line 1");
}

TEST_CASE("tags: the transcript is aligned to the timed words despite differences", "[io][tags]") {
  // The timings (an ASR's) write "10" and drop "the"; the transcript has capitals, punctuation,
  // a typographic apostrophe and an extra word.
  const auto words = timed(
      "when I was at university which is almost more than 10 years ago the community security");
  const std::string text =
      "When I was at university, which is almost more than ten (1232 FOREFINGER SPIRAL) years ago\n"
      "the community\xE2\x80\x99s really (2121 THUMB DOWN) security";
  const auto tags = parse_tagged_transcript(text, "t.txt", words);
  REQUIRE(tags.size() == 2);
  CHECK(words[*tags[0].word].text == "10");  // "ten" is substituted for "10"
  // "really" is not in the timings: the tag goes to the nearest aligned word before it.
  CHECK(words[*tags[1].word].text == "community");
  CHECK(tags[1].where == "t.txt: line 2");
  // Punctuation-only tokens carry no tag: the tag goes to the word before them.
  const auto t2 =
      parse_tagged_transcript("stop -- (FIST PUNCH) my car", "p.txt", timed("stop my car"));
  CHECK(t2.at(0).word == std::optional<std::size_t>(0));
}

TEST_CASE("tags: malformed tagged transcripts are refused with the line", "[io][tags]") {
  const auto words = timed("stop my car");
  check_input_error([&] { parse_tagged_transcript("(FIST PUNCH) stop my car", "t.txt", words); },
                    {"t.txt", "line 1", "no word before it"});
  check_input_error([&] { parse_tagged_transcript("stop my\ncar (FIST PUNCH", "t.txt", words); },
                    {"t.txt", "line 2", "not closed"});
  check_input_error([&] { parse_tagged_transcript("stop (A (B) my car", "t.txt", words); },
                    {"t.txt", "not closed"});
  check_input_error([&] { parse_tagged_transcript("stop) my car", "t.txt", words); },
                    {"t.txt", "')' without"});
  check_input_error([&] { parse_tagged_transcript("stop () my car", "t.txt", words); },
                    {"t.txt", "empty tag"});
  check_input_error(
      [&] { parse_tagged_transcript("an entirely different (X) sentence here", "t.txt", words); },
      {"t.txt", "does not match the word timings"});
  check_input_error([&] { parse_tagged_transcript("stop (X) my car", "t.txt", {}); },
                    {"t.txt", "hold no words"});
  CHECK(parse_tagged_transcript("stop my car", "t.txt", words).empty());
  // parse_tags tells the two forms apart.
  CHECK(parse_tags(" [{\"gesture\": \"x\", \"word\": 2}]", "a", words).at(0).word ==
        std::optional<std::size_t>(2));
  CHECK(parse_tags("stop my (x) car", "b", words).at(0).word == std::optional<std::size_t>(1));
}
