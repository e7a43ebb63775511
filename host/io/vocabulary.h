#pragma once
// The word vocabulary of a model: id 0 = PAD (no word), 1 = UNK (a word the model never saw).
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace sigcl::io {

constexpr std::int64_t kPadToken = 0;
constexpr std::int64_t kUnkToken = 1;
constexpr std::size_t kMaxVocabulary = 1 << 22;

// The form words are compared in, here and in the reference tools: ASCII letters lower-cased,
// the typographic apostrophe U+2019 read as ', every other ASCII punctuation character removed,
// apostrophes then trimmed from both ends ("It's," → "it's", "'Hello'" → "hello", "U.S." →
// "us"). Non-ASCII letters are kept as they are.
std::string normalize_word(std::string_view word);

class Vocabulary {
 public:
  Vocabulary() = default;
  // tokens[i] is the word of id i; ids 0 and 1 are PAD and UNK whatever their text. Entries are
  // normalised; a later duplicate keeps the first id.
  explicit Vocabulary(std::vector<std::string> tokens);
  // A JSON array of strings (index = id).
  static Vocabulary parse_json(std::string_view text, const std::string& origin);

  std::size_t size() const { return tokens_.size(); }
  const std::string& token(std::int64_t id) const {
    return tokens_.at(static_cast<std::size_t>(id));
  }
  // PAD for a word that normalises to "", UNK for one not in the vocabulary.
  std::int64_t id(std::string_view word) const;

 private:
  std::vector<std::string> tokens_;
  std::unordered_map<std::string, std::int64_t> ids_;
};

}  // namespace sigcl::io
