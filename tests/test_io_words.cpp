#include <catch2/catch.hpp>

#include "host/io/words.h"
#include "tests/support.h"
#include "tests/test_io_support.h"

using namespace sigcl;
using namespace sigcl::io;
using sigcl::test::check_input_error;

namespace {

struct Interval {
  double a, b;
  const char* text;
};

std::string long_textgrid(const std::vector<std::pair<std::string, std::vector<Interval>>>& tiers) {
  std::string s =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0 \nxmax = 3 \ntiers? "
      "<exists> \nsize = " +
      std::to_string(tiers.size()) + " \nitem []: \n";
  int k = 0;
  for (const auto& [name, iv] : tiers) {
    s += "    item [" + std::to_string(++k) +
         "]:\n        class = \"IntervalTier\" \n        name = \"" + name +
         "\" \n        xmin = 0 \n        xmax = 3 \n        intervals: size = " +
         std::to_string(iv.size()) + " \n";
    int i = 0;
    for (const auto& v : iv)
      s += "        intervals [" + std::to_string(++i) +
           "]:\n            xmin = " + std::to_string(v.a) +
           " \n            xmax = " + std::to_string(v.b) + " \n            text = \"" + v.text +
           "\" \n";
  }
  return s;
}

std::string short_textgrid(const std::vector<Interval>& iv) {
  std::string s =
      "File type = \"ooTextFile\"\nObject class = "
      "\"TextGrid\"\n\n0\n3\n<exists>\n1\n\"IntervalTier\"\n\"words\"\n0\n3\n" +
      std::to_string(iv.size()) + "\n";
  for (const auto& v : iv)
    s += std::to_string(v.a) + "\n" + std::to_string(v.b) + "\n\"" + v.text + "\"\n";
  return s;
}

const std::vector<Interval> kSpeech = {{0, 0.5, ""},   {0.5, 0.9, "Hello"}, {0.9, 1.4, "world,"},
                                       {1.4, 1.6, ""}, {1.6, 2.2, "it's"},  {2.2, 3, "me"}};

void check_speech(const std::vector<Word>& w) {
  REQUIRE(w.size() == 4);  // silences dropped
  CHECK(w[0].text == "Hello");
  CHECK(w[0].start == 0.5);
  CHECK(w[0].end == 0.9);
  CHECK(w[1].text == "world,");
  CHECK(w[2].text == "it's");
  CHECK(w[3].end == 3);
}

}  // namespace

TEST_CASE("words: TextGrid long and short formats give the same words", "[io][words]") {
  check_speech(parse_textgrid(long_textgrid({{"words", kSpeech}}), "a.TextGrid"));
  check_speech(parse_textgrid(short_textgrid(kSpeech), "b.TextGrid"));
  // UTF-16 (Praat's choice for non-ASCII text) with a BOM, little-endian.
  const std::string utf8 = short_textgrid(kSpeech);
  std::string utf16 = "\xFF\xFE";
  for (char c : utf8) utf16 += std::string{c, '\0'};
  check_speech(parse_words(utf16, "c.TextGrid"));
  // Quotes inside text are doubled.
  const auto q = parse_textgrid(short_textgrid({{0, 1, "say \"\"hi\"\""}}), "q.TextGrid");
  CHECK(q.at(0).text == "say \"hi\"");
}

TEST_CASE("words: the tier named words is chosen, else the first interval tier", "[io][words]") {
  const std::vector<Interval> phones = {{0, 1, "HH"}, {1, 2, "AH"}};
  const auto w =
      parse_textgrid(long_textgrid({{"phones", phones}, {"words", kSpeech}}), "t.TextGrid");
  CHECK(w.size() == 4);
  const auto first =
      parse_textgrid(long_textgrid({{"phones", phones}, {"other", kSpeech}}), "t.TextGrid");
  REQUIRE(first.size() == 2);
  CHECK(first[0].text == "HH");
  // A point tier before the interval tier is skipped over.
  std::string s =
      "File type = \"ooTextFile\"\nObject class = "
      "\"TextGrid\"\n0\n3\n<exists>\n2\n\"TextTier\"\n\"beats\"\n0\n3\n2\n"
      "0.5\n\"b\"\n1.5\n\"b\"\n\"IntervalTier\"\n\"words\"\n0\n3\n1\n0\n1\n\"yes\"\n";
  const auto p = parse_textgrid(s, "p.TextGrid");
  REQUIRE(p.size() == 1);
  CHECK(p[0].text == "yes");
}

TEST_CASE("words: Whisper JSON words are read across segments", "[io][words]") {
  const std::string json = R"({"text": "Hello world", "segments": [
      {"id": 0, "words": [{"word": " Hello", "start": 0.5, "end": 0.9, "probability": 0.9}]},
      {"id": 1, "words": [{"word": " world,", "start": 0.9, "end": 1.4}, {"word": " ", "start": 1.4, "end": 1.5}]}]})";
  const auto w = parse_words(json, "w.json");
  REQUIRE(w.size() == 2);
  CHECK(w[0].text == "Hello");
  CHECK(w[1].text == "world,");
  CHECK(w[1].start == 0.9);
}

TEST_CASE("words: bad timings are refused naming the file and the words", "[io][words]") {
  check_input_error(
      [] {
        parse_textgrid(short_textgrid({{0, 1, "a"}, {0.8, 1.5, "b"}}), "o.TextGrid");
      },
      {"o.TextGrid", "word 1 \"b\"", "overlaps", "word 0 \"a\""});
  const std::string unordered = R"({"segments": [{"words": [{"word": "a", "start": 1.0, "end": 1.2},
                                                            {"word": "b", "start": 0.2, "end": 0.4}]}]})";
  check_input_error([&] { parse_whisper_json(unordered, "u.json"); }, {"u.json", "out of order"});
  check_input_error(
      [] {
        parse_textgrid(short_textgrid({{-1, 1, "a"}}), "n.TextGrid");
      },
      {"n.TextGrid", "negative"});
  check_input_error(
      [] {
        parse_textgrid(short_textgrid({{2, 1, "a"}}), "r.TextGrid");
      },
      {"r.TextGrid", "ends", "before it starts"});
  std::string nan_grid = short_textgrid({{0, 1, "a"}});
  nan_grid.replace(nan_grid.rfind("1.000000"), 8, "nan");
  check_input_error([&] { parse_textgrid(nan_grid, "nan.TextGrid"); },
                    {"nan.TextGrid", "line", "finite"});
  check_input_error(
      [] {
        parse_whisper_json(
            R"({"segments": [{"words": [{"word": "a", "start": 0, "end": 1e999}]}]})", "inf.json");
      },
      {"inf.json"});
  // Touching words, written with rounding, are not an overlap.
  CHECK(parse_textgrid(short_textgrid({{0, 1.0000001, "a"}, {1, 2, "b"}}), "ok").size() == 2);
}

TEST_CASE("words: malformed files are refused with one line naming the file and the place",
          "[io][words]") {
  check_input_error([] { parse_words("", "e.TextGrid"); }, {"e.TextGrid", "empty"});
  check_input_error([] { parse_words("   \n ", "s.json"); }, {"s.json", "empty"});
  const std::string grid = short_textgrid(kSpeech);
  check_input_error([&] { parse_textgrid(grid.substr(0, grid.size() / 2), "cut.TextGrid"); },
                    {"cut.TextGrid", "unexpected end of file"});
  check_input_error(
      [] {
        parse_textgrid("File type = \"ooTextFile\"\nObject class = \"Sound\"\n", "snd.TextGrid");
      },
      {"snd.TextGrid", "object class", "Sound"});
  check_input_error([] { parse_textgrid("hello there", "x.TextGrid"); },
                    {"x.TextGrid", "line 1", "file type"});
  check_input_error(
      [] {
        parse_textgrid(
            "File type = \"ooTextFile\"\nObject class = "
            "\"TextGrid\"\n0\n3\n<exists>"
            "\n1\n\"IntervalTier\"\n\"words\"\n0\n3\n1\n0\nabc\n\"x\"\n",
            "l.TextGrid");
      },
      {"l.TextGrid", "line 13", "interval xmax"});
  check_input_error([] { parse_whisper_json("{\"segments\": [", "t.json"); },
                    {"t.json", "invalid JSON", "line 1"});
  check_input_error([] { parse_whisper_json("{\"text\": \"hi\"}", "m.json"); },
                    {"m.json", "missing \"segments\""});
  check_input_error([] { parse_whisper_json(R"({"segments": [{"text": "hi"}]})", "nw.json"); },
                    {"nw.json", "segments[0]", "word timestamps"});
  check_input_error(
      [] {
        parse_whisper_json(R"({"segments": [{"words": [{"word": "a", "start": "0"}]}]})", "f.json");
      },
      {"f.json", "segments[0].words[0].start", "expected a number"});
  check_input_error(
      [] {
        parse_whisper_json(R"({"segments": [{"words": [{"word": "a", "start": 0}]}]})", "g.json");
      },
      {"g.json", "segments[0].words[0]", "missing \"end\""});
  const std::string deep = std::string(200, '[') + std::string(200, ']');
  check_input_error([&] { parse_whisper_json(deep, "deep.json"); }, {"deep.json", "nests deeper"});
  check_input_error([] { load_words("/nonexistent/w.TextGrid"); },
                    {"/nonexistent/w.TextGrid", "No such file"});
}

TEST_CASE("frame_tokens: each frame takes the word at its centre time", "[io][words]") {
  const Vocabulary vocab({"<pad>", "<unk>", "hello", "world", "it's"});
  CHECK(vocab.id("Hello!") == 2);
  CHECK(vocab.id("WORLD,") == 3);
  CHECK(vocab.id("It\xE2\x80\x99s") == 4);  // typographic apostrophe
  CHECK(vocab.id("'it's'") == 4);
  CHECK(vocab.id("...") == kPadToken);
  CHECK(vocab.id("zebra") == kUnkToken);
  CHECK(normalize_word("U.S.") == "us");

  const std::vector<Word> words = {
      {"Hello", 0.5, 0.9}, {"world,", 0.9, 1.4}, {"zebra", 1.6, 2.0}, {"?!", 2.0, 2.5}};
  const auto tok = frame_tokens(words, vocab, 90, 30);
  REQUIRE(tok.size() == 90);
  for (int n = 0; n < 90; ++n) {
    const double t = (n + 0.5) / 30;  // the rule documented in words.h / docs/decisions.md
    const std::int64_t expected = t >= 0.5 && t < 0.9   ? 2
                                  : t >= 0.9 && t < 1.4 ? 3
                                  : t >= 1.6 && t < 2.0 ? kUnkToken
                                                        : kPadToken;
    INFO("frame " << n);
    CHECK(tok[n] == expected);
  }
  CHECK(tok[14] == kPadToken);  // centre 0.4833 s: before "Hello"
  CHECK(tok[15] == 2);          // centre 0.5167 s
  CHECK(frame_tokens({}, vocab, 5, 30) == std::vector<std::int64_t>(5, kPadToken));
}

TEST_CASE("vocabulary: JSON arrays load with ids by position", "[io][words]") {
  const Vocabulary v = Vocabulary::parse_json(R"(["<pad>", "<unk>", "Stop", "car"])", "vocab.json");
  CHECK(v.size() == 4);
  CHECK(v.id("stop") == 2);
  CHECK(v.id("car.") == 3);
  check_input_error([] { Vocabulary::parse_json(R"(["<pad>"])", "v.json"); },
                    {"v.json", "PAD and UNK"});
  check_input_error([] { Vocabulary::parse_json(R"(["<pad>", "<unk>", 3])", "v.json"); },
                    {"v.json", "[2]", "string"});
}
