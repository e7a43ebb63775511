#pragma once
// What every accepted word list must satisfy (io/words.h), and the frame tokens made from it.
#include <cmath>
#include <vector>

#include "fuzz/harness.h"
#include "host/io/words.h"

namespace sigcl::fuzz {

inline void check_words(const std::vector<io::Word>& words, const char* target) {
  expect(words.size() <= io::kMaxWords, target, "more words than kMaxWords");
  for (std::size_t i = 0; i < words.size(); ++i) {
    const auto& w = words[i];
    expect(!w.text.empty(), target, "a blank word was kept");
    expect(std::isfinite(w.start) && std::isfinite(w.end) && w.start >= 0 && w.end >= w.start,
           target, "a word with bad times was accepted");
    if (i) expect(w.start >= words[i - 1].start, target, "words out of order were accepted");
  }
  static const io::Vocabulary vocab(
      {"<pad>", "<unk>", "hello", "everyone", "and", "welcome", "it's"});
  const auto tokens = io::frame_tokens(words, vocab, 300, 30);
  expect(tokens.size() == 300, target, "frame_tokens returned another length");
  for (auto t : tokens)
    expect(t >= 0 && t < static_cast<std::int64_t>(vocab.size()), target,
           "token outside the vocabulary");
}

}  // namespace sigcl::fuzz
