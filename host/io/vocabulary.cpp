#include "host/io/vocabulary.h"

#include "host/io/input_file.h"
#include "host/io/json_input.h"

namespace sigcl::io {

std::string normalize_word(std::string_view w) {
  std::string out;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const auto c = static_cast<unsigned char>(w[i]);
    if (c == 0xE2 && i + 2 < w.size() && w[i + 1] == '\x80' && w[i + 2] == '\x99') {  // ’
      out += '\'';
      i += 2;
    } else if (c == '\'') {
      out += '\'';
    } else if (c < 0x80 && (std::ispunct(c) || std::isspace(c) || std::iscntrl(c))) {
      continue;
    } else {
      out += static_cast<char>(c < 0x80 ? std::tolower(c) : c);
    }
  }
  const auto first = out.find_first_not_of('\'');
  if (first == std::string::npos) return {};
  return out.substr(first, out.find_last_not_of('\'') - first + 1);
}

Vocabulary::Vocabulary(std::vector<std::string> tokens) : tokens_(std::move(tokens)) {
  for (std::size_t i = 2; i < tokens_.size(); ++i) {
    tokens_[i] = normalize_word(tokens_[i]);
    if (!tokens_[i].empty()) ids_.emplace(tokens_[i], static_cast<std::int64_t>(i));
  }
}

Vocabulary Vocabulary::parse_json(std::string_view text, const std::string& origin) {
  const nlohmann::json doc = io::parse_json(text, origin);
  const JsonField root(doc, origin);
  const std::size_t n = root.array_size(kMaxVocabulary);
  if (n < 2)
    fail_input(origin, "expected at least PAD and UNK, got " + std::to_string(n) + " entries");
  std::vector<std::string> tokens;
  tokens.reserve(n);
  for (std::size_t i = 0; i < n; ++i) tokens.push_back(root.at(i).as_string());
  return Vocabulary(std::move(tokens));
}

std::int64_t Vocabulary::id(std::string_view word) const {
  const std::string key = normalize_word(word);
  if (key.empty()) return kPadToken;
  const auto it = ids_.find(key);
  return it == ids_.end() ? kUnkToken : it->second;
}

}  // namespace sigcl::io
