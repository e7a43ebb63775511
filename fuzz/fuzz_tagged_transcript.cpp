// The paper's inline-tagged transcript ("stop (1133 FIST PUNCH) my car"), aligned against the
// demo's fixed word list.
#include "fuzz/harness.h"
#include "host/io/tags.h"

namespace {

const std::vector<sigcl::io::Word>& demo_words() {
  static const std::vector<sigcl::io::Word> words = [] {
    const char* text[] = {"hello",     "everyone", "and",  "welcome", "to",
                          "this",      "short",    "demo", "of",      "gesture",
                          "synthesis", "don't",    "stop", "my",      "car"};
    std::vector<sigcl::io::Word> w;
    double t = 0.3;
    for (const char* s : text) {
      w.push_back({s, t, t + 0.4});
      t += 0.5;
    }
    return w;
  }();
  return words;
}

}  // namespace

SIGCL_FUZZ_TARGET(tagged_transcript) {
  const auto& words = demo_words();
  const auto tags = sigcl::io::parse_tagged_transcript(bytes, "fuzz.txt", words);
  sigcl::fuzz::expect(tags.size() <= sigcl::io::kMaxTags, "tagged_transcript",
                      "more tags than kMaxTags");
  for (const auto& t : tags)
    sigcl::fuzz::expect(t.word && *t.word < words.size() && !t.gesture.empty(), "tagged_transcript",
                        "a tag placed outside the word list");
}
