#pragma once
// What of an audio file reaches libsndfile. sigcl reads RIFF/WAVE, AIFF/AIFC, FLAC and Ogg, told
// by their magic bytes; a WAV or AIFF is rebuilt from its format and sample chunks alone, each
// checked to lie inside the file. Metadata chunks (LIST/INFO, bext, cue, ID3, markers, ...)
// never reach libsndfile: its parsers for them hang on hostile sizes (fuzz/README.md), and
// speech needs none of them. Everything else libsndfile knows (MP3, Wave64, RF64, CAF, the rare
// formats) is refused.
#include <string>
#include <string_view>

namespace sigcl::io {

struct AudioContainer {
  const char* kind = "";  // "WAV", "AIFF", "FLAC" or "Ogg"
  std::string bytes;      // what libsndfile decodes: the rebuilt WAV/AIFF, a FLAC or Ogg as it was
};

// InputError naming `origin` for another format, a chunk running past the end of the file
// ("truncated"), or a WAV/AIFF without its format or sample chunk.
AudioContainer audio_container(std::string_view bytes, const std::string& origin);

}  // namespace sigcl::io
