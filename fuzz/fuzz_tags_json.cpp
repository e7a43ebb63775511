// Gesture tags as JSON, against a transcript of 12 words.
#include "fuzz/harness.h"
#include "host/io/tags.h"

SIGCL_FUZZ_TARGET(tags_json) {
  constexpr std::size_t kWords = 12;
  const auto tags = sigcl::io::parse_tags_json(bytes, "fuzz.json", kWords);
  sigcl::fuzz::expect(tags.size() <= sigcl::io::kMaxTags, "tags_json", "more tags than kMaxTags");
  for (const auto& t : tags) {
    sigcl::fuzz::expect(t.word.has_value() != t.time.has_value(), "tags_json",
                        "a tag needs a word or a time");
    if (t.word)
      sigcl::fuzz::expect(*t.word < kWords, "tags_json", "word index beyond the transcript");
    if (t.time) sigcl::fuzz::expect(*t.time >= 0, "tags_json", "negative tag time");
    sigcl::fuzz::expect(!t.gesture.empty() && t.gesture.size() <= sigcl::io::kMaxTagChars,
                        "tags_json", "gesture name length");
  }
}
