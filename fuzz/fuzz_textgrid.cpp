// Praat TextGrid → word timings → frame tokens.
#include <cmath>

#include "fuzz/harness.h"
#include "fuzz/word_checks.h"
#include "host/io/words.h"

SIGCL_FUZZ_TARGET(textgrid) {
  const auto words = sigcl::io::parse_textgrid(bytes, "fuzz.TextGrid");
  sigcl::fuzz::check_words(words, "textgrid");
}
