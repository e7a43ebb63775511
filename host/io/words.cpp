#include "host/io/words.h"

#include <algorithm>
#include <cmath>

#include "host/io/input_file.h"
#include "host/io/json_input.h"
#include "host/io/utf.h"

namespace sigcl::io {
namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  return a == std::string::npos ? std::string()
                                : s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

std::string describe(const std::vector<Word>& words, std::size_t i) {
  char buf[64];
  std::snprintf(buf, sizeof buf, " [%.3f, %.3f]", words[i].start, words[i].end);
  return "word " + std::to_string(i) + " " + io::quoted(words[i].text) + buf;
}

// WhisperX leaves `start` and `end` off words it could not align (numerals, some symbols). A
// run of such words shares the gap between its timed neighbours evenly, in order; a run before
// the first timed word fills [0, its start), one after the last sits at the last end (length
// 0). docs/decisions.md states the rule.
void interpolate_untimed(std::vector<Word>& words, const std::vector<bool>& timed,
                         const std::string& origin) {
  if (std::find(timed.begin(), timed.end(), true) == timed.end())
    fail_input(origin,
               "no word has \"start\" and \"end\" times (run Whisper with word "
               "timestamps)");
  for (std::size_t a = 0; a < words.size();) {
    if (timed[a]) {
      ++a;
      continue;
    }
    std::size_t b = a;
    while (b < words.size() && !timed[b]) ++b;  // untimed run [a, b)
    const double from = a > 0 ? words[a - 1].end : 0.0;
    const double to = b < words.size() ? std::max(from, words[b].start) : from;
    const double step = (to - from) / double(b - a);
    for (std::size_t i = a; i < b; ++i) {
      words[i].start = from + step * double(i - a);
      words[i].end = i + 1 == b ? to : from + step * double(i + 1 - a);
    }
    a = b;
  }
}

}  // namespace

void validate_words(const std::vector<Word>& words, const std::string& origin) {
  if (words.size() > kMaxWords)
    fail_input(origin, std::to_string(words.size()) + " words, more than the limit of " +
                           std::to_string(kMaxWords));
  for (std::size_t i = 0; i < words.size(); ++i) {
    const Word& w = words[i];
    if (!std::isfinite(w.start) || !std::isfinite(w.end))
      fail_input(origin, describe(words, i) + ": times must be finite");
    if (w.start < 0) fail_input(origin, describe(words, i) + ": negative start time");
    if (w.end < w.start) fail_input(origin, describe(words, i) + ": ends before it starts");
    if (i == 0) continue;
    if (w.start < words[i - 1].start)
      fail_input(origin, describe(words, i) + " is out of order: it starts before " +
                             describe(words, i - 1));
    if (w.start < words[i - 1].end - kWordTimeTolerance)
      fail_input(origin, describe(words, i) + " overlaps " + describe(words, i - 1));
  }
}

std::vector<Word> parse_whisper_json(std::string_view text, const std::string& origin) {
  const nlohmann::json doc = parse_json(text, origin);
  const JsonField root(doc, origin);
  if (!root.is_object()) root.fail("an object with \"segments\"");
  const JsonField segments = root.at("segments");
  std::vector<Word> words;
  std::vector<bool> timed;
  const std::size_t n_seg = segments.array_size(kMaxWords);
  for (std::size_t s = 0; s < n_seg; ++s) {
    const JsonField seg = segments.at(s);
    if (!seg.has("words")) {
      if (!seg.is_object()) seg.fail("an object");
      fail_input(origin, seg.path() + ": missing \"words\" (run Whisper with word timestamps)");
    }
    const JsonField list = seg.at("words");
    const std::size_t n = list.array_size(kMaxWords);
    for (std::size_t i = 0; i < n; ++i) {
      const JsonField w = list.at(i);
      Word word;
      word.text = trim(w.at("word").as_string());
      // Neither time: interpolated below. Only one of them is a malformed word, refused here.
      const bool has_times = w.has("start") || w.has("end");
      if (has_times) {
        word.start = w.at("start").as_number();
        word.end = w.at("end").as_number();
      }
      if (word.text.empty()) continue;
      words.push_back(std::move(word));
      timed.push_back(has_times);
      if (words.size() > kMaxWords)
        fail_input(origin, "more than " + std::to_string(kMaxWords) + " words");
    }
  }
  if (!words.empty()) interpolate_untimed(words, timed, origin);
  validate_words(words, origin);
  return words;
}

std::vector<Word> parse_words(std::string_view bytes, const std::string& origin) {
  const std::string text = text_to_utf8(bytes);
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos)
    fail_input(origin, "empty file, expected word timings (TextGrid or Whisper JSON)");
  return text[first] == '{' ? parse_whisper_json(text, origin) : parse_textgrid(text, origin);
}

std::vector<Word> load_words(const std::string& path) {
  return parse_words(read_input_file(path, kMaxTextBytes), path);
}

std::vector<std::int64_t> frame_tokens(const std::vector<Word>& words, const Vocabulary& vocab,
                                       int n_frames, int fps) {
  std::vector<std::int64_t> tokens(static_cast<std::size_t>(std::max(0, n_frames)), kPadToken);
  std::size_t w = 0;
  for (int n = 0; n < n_frames; ++n) {
    const double t = (n + 0.5) / fps;
    while (w < words.size() && words[w].end <= t) ++w;  // words are in time order
    if (w < words.size() && words[w].start <= t)
      tokens[static_cast<std::size_t>(n)] = vocab.id(words[w].text);
  }
  return tokens;
}

}  // namespace sigcl::io
