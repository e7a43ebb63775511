#include "host/io/tags.h"

#include <algorithm>
#include <cstdint>

#include "host/io/input_file.h"
#include "host/io/json_input.h"
#include "host/io/utf.h"

namespace sigcl::io {
namespace {

std::string collapse_spaces(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += c;
    }
  }
  if (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// For each of `a`'s items, the index of `b`'s item it aligns with (match or substitution), or
// -1; and how many aligned items are equal.
std::vector<std::ptrdiff_t> align(const std::vector<std::string>& a,
                                  const std::vector<std::string>& b, std::size_t* matches) {
  const std::size_t n = a.size(), m = b.size();
  enum : std::uint8_t { kDiag, kUp, kLeft };
  std::vector<std::uint8_t> move((n + 1) * (m + 1));
  std::vector<std::uint32_t> prev(m + 1), cur(m + 1);
  for (std::size_t j = 0; j <= m; ++j) prev[j] = static_cast<std::uint32_t>(j), move[j] = kLeft;
  for (std::size_t i = 1; i <= n; ++i) {
    cur[0] = static_cast<std::uint32_t>(i);
    move[i * (m + 1)] = kUp;
    for (std::size_t j = 1; j <= m; ++j) {
      const std::uint32_t diag = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      const std::uint32_t up = prev[j] + 1, left = cur[j - 1] + 1;
      std::uint8_t mv = kDiag;
      std::uint32_t best = diag;
      if (up < best) best = up, mv = kUp;
      if (left < best) best = left, mv = kLeft;
      cur[j] = best;
      move[i * (m + 1) + j] = mv;
    }
    std::swap(prev, cur);
  }
  std::vector<std::ptrdiff_t> map(n, -1);
  *matches = 0;
  for (std::size_t i = n, j = m; i > 0 || j > 0;) {
    const std::uint8_t mv = move[i * (m + 1) + j];
    if (mv == kDiag && i > 0 && j > 0) {
      map[i - 1] = static_cast<std::ptrdiff_t>(j - 1);
      if (a[i - 1] == b[j - 1]) ++*matches;
      --i, --j;
    } else if (mv == kUp && i > 0) {
      --i;
    } else {
      --j;
    }
  }
  return map;
}

}  // namespace

std::vector<Tag> parse_tags_json(std::string_view text, const std::string& origin,
                                 std::size_t n_words) {
  const nlohmann::json doc = parse_json(text, origin);
  const JsonField root(doc, origin);
  const JsonField list = root.is_object() && root.has("tags") ? root.at("tags") : root;
  const std::size_t n = list.array_size(kMaxTags);
  std::vector<Tag> tags;
  for (std::size_t i = 0; i < n; ++i) {
    const JsonField e = list.at(i);
    if (!e.is_object()) e.fail("an object {\"gesture\", \"word\" or \"time\"}");
    Tag tag;
    tag.where = origin + ": " + e.path();
    tag.gesture = collapse_spaces(e.at("gesture").as_id());
    if (tag.gesture.empty() || tag.gesture.size() > kMaxTagChars)
      fail_input(origin, e.path() + ".gesture: expected 1.." + std::to_string(kMaxTagChars) +
                             " characters");
    const bool by_word = e.has("word"), by_time = e.has("time");
    if (by_word == by_time)
      fail_input(origin, e.path() + ": expected exactly one of \"word\" and \"time\"");
    if (by_word) {
      const JsonField w = e.at("word");
      const std::int64_t k = w.as_integer();
      if (k < 0)
        fail_input(origin, w.path() + ": word index " + std::to_string(k) + " is negative");
      if (static_cast<std::uint64_t>(k) >= n_words)
        fail_input(origin, w.path() + ": word index " + std::to_string(k) +
                               " is beyond the transcript (" + std::to_string(n_words) +
                               " words, indices 0.." +
                               (n_words ? std::to_string(n_words - 1) : std::string("none")) + ")");
      tag.word = static_cast<std::size_t>(k);
    } else {
      const JsonField t = e.at("time");
      const double s = t.as_number();
      if (s < 0) fail_input(origin, t.path() + ": time " + number_text(s) + " s is negative");
      tag.time = s;
    }
    tags.push_back(std::move(tag));
  }
  return tags;
}

std::vector<Tag> parse_tagged_transcript(std::string_view bytes, const std::string& origin,
                                         const std::vector<Word>& words) {
  const std::string text = text_to_utf8(bytes);
  std::vector<std::string> said;  // the transcript's words, normalised
  struct Pending {
    Tag tag;
    std::ptrdiff_t after;  // index into `said` of the word before the tag
  };
  std::vector<Pending> pending;
  int line = 1;
  std::string word;
  auto end_word = [&] {
    const std::string w = normalize_word(word);
    if (!w.empty()) said.push_back(w);  // pure punctuation is no word to hang a tag on
    word.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '(') {
      end_word();
      const std::size_t close = text.find_first_of("()", i + 1);
      if (close == std::string::npos || text[close] == '(')
        fail_input(origin,
                   "line " + std::to_string(line) + ": tag opened with '(' is not closed with ')'");
      const std::string inner(text.substr(i + 1, close - i - 1));
      Pending p{{collapse_spaces(inner), std::nullopt, std::nullopt,
                 origin + ": line " + std::to_string(line)},
                static_cast<std::ptrdiff_t>(said.size()) - 1};
      if (p.tag.gesture.empty())
        fail_input(origin, "line " + std::to_string(line) + ": empty tag ()");
      if (p.tag.gesture.size() > kMaxTagChars)
        fail_input(origin, "line " + std::to_string(line) + ": tag longer than " +
                               std::to_string(kMaxTagChars) + " characters");
      if (p.after < 0)
        fail_input(origin, "line " + std::to_string(line) + ": tag (" + p.tag.gesture +
                               ") has no word before it");
      for (std::size_t k = i; k < close; ++k) line += text[k] == '\n';
      pending.push_back(std::move(p));
      if (pending.size() > kMaxTags)
        fail_input(origin, "more than " + std::to_string(kMaxTags) + " tags");
      i = close;
    } else if (c == ')') {
      fail_input(origin, "line " + std::to_string(line) + ": ')' without a '(' before it");
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      end_word();
      line += c == '\n';
    } else {
      word += c;
    }
  }
  end_word();
  if (said.size() > kMaxWords)
    fail_input(origin, "more than " + std::to_string(kMaxWords) + " words");

  std::vector<std::string> timed;  // the word list's normalised words that can carry a tag
  std::vector<std::size_t> timed_index;
  for (std::size_t k = 0; k < words.size(); ++k) {
    std::string w = normalize_word(words[k].text);
    if (w.empty()) continue;
    timed.push_back(std::move(w));
    timed_index.push_back(k);
  }
  if (pending.empty()) return {};
  if (timed.empty())
    fail_input(origin, "the transcript has tags but the word timings hold no words");
  if (said.size() * timed.size() > kMaxAlignmentCells)
    fail_input(origin, "aligning " + std::to_string(said.size()) + " transcript words with " +
                           std::to_string(timed.size()) + " timed words exceeds the limit of " +
                           std::to_string(kMaxAlignmentCells) +
                           " cells; split the utterance or give the tags as JSON");
  std::size_t matches = 0;
  const std::vector<std::ptrdiff_t> map = align(said, timed, &matches);
  const std::size_t shorter = std::min(said.size(), timed.size());
  if (2 * matches < shorter)
    fail_input(origin, "the transcript does not match the word timings: only " +
                           std::to_string(matches) + " of " + std::to_string(shorter) +
                           " words agree");
  std::vector<Tag> tags;
  for (auto& p : pending) {
    std::ptrdiff_t k = p.after;
    while (k >= 0 && map[static_cast<std::size_t>(k)] < 0) --k;  // nearest aligned word before it
    if (k < 0)
      for (k = p.after;
           k < static_cast<std::ptrdiff_t>(map.size()) && map[static_cast<std::size_t>(k)] < 0;)
        ++k;
    p.tag.word = timed_index[static_cast<std::size_t>(map[static_cast<std::size_t>(k)])];
    tags.push_back(std::move(p.tag));
  }
  return tags;
}

std::vector<Tag> parse_tags(std::string_view bytes, const std::string& origin,
                            const std::vector<Word>& words) {
  const std::string text = text_to_utf8(bytes);
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos)
    fail_input(origin, "empty file, expected tags (JSON or a tagged transcript)");
  if (text[first] == '[' || text[first] == '{') return parse_tags_json(text, origin, words.size());
  return parse_tagged_transcript(text, origin, words);
}

std::vector<Tag> load_tags(const std::string& path, const std::vector<Word>& words) {
  return parse_tags(read_input_file(path, kMaxTextBytes), path, words);
}

}  // namespace sigcl::io
