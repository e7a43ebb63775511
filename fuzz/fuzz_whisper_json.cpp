// Whisper-style JSON (segments[].words[]) → word timings → frame tokens.
#include "fuzz/harness.h"
#include "fuzz/word_checks.h"
#include "host/io/words.h"

SIGCL_FUZZ_TARGET(whisper_json) {
  const auto words = sigcl::io::parse_whisper_json(bytes, "fuzz.json");
  sigcl::fuzz::check_words(words, "whisper_json");
}
