#pragma once
// Gesture tags: which bank gesture goes where. As JSON — `[{"gesture": "<id or name>",
// "word": <index>}]` or `{"gesture": ..., "time": <seconds>}` entries, the array at the top level
// or under "tags" — or as the paper's inline-tagged transcript, `... stop (1133 FIST PUNCH) my
// car ...`, where a parenthesised tag applies to the word before it.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "host/io/words.h"

namespace sigcl::io {

constexpr std::size_t kMaxTags = 10000;
constexpr std::size_t kMaxTagChars = 200;
// The transcript is aligned to the word list by edit distance over an n×m table; beyond this
// many cells (e.g. 4000 × 4000 words) the transcript must be split or the tags given as JSON.
constexpr std::size_t kMaxAlignmentCells = std::size_t(16) << 20;

struct Tag {
  std::string gesture;              // id or name, as written; GestureBank::find resolves it
  std::optional<std::size_t> word;  // index into the word list, or
  std::optional<double> time;       // seconds (then s_k = e_k = time)
  std::string where;                // "tags.json: [2]", "tags.txt: line 3": for later messages
};

// `n_words`: the length of the word list; a word index at or beyond it is an error.
std::vector<Tag> parse_tags_json(std::string_view text, const std::string& origin,
                                 std::size_t n_words);

// The transcript's words are matched to `words` by a minimum-edit-distance alignment of their
// normalised forms (normalize_word; match 0, substitution/insertion/deletion 1). A tag goes to
// the list word aligned with the transcript word before it; when that word has no counterpart
// (the transcript has a word the list lacks), to the nearest aligned word before it, else after
// it. Fewer than half the words agreeing means the two texts are not the same speech: an error.
std::vector<Tag> parse_tagged_transcript(std::string_view text, const std::string& origin,
                                         const std::vector<Word>& words);

// JSON when the text starts with '[' or '{', else a tagged transcript.
std::vector<Tag> parse_tags(std::string_view text, const std::string& origin,
                            const std::vector<Word>& words);
std::vector<Tag> load_tags(const std::string& path, const std::vector<Word>& words);

}  // namespace sigcl::io
