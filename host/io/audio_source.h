#pragma once
// One decoder's view of an audio file for decode_audio (audio.cpp), which checks what it reports
// against the limits of audio.h before reading any sample.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace sigcl::io {

class AudioSource {
 public:
  virtual ~AudioSource() = default;
  // Up to `n` frames of interleaved samples into `interleaved` (room for n * channels); the
  // number read, 0 at the end or on an error.
  virtual std::int64_t read(float* interleaved, std::int64_t n) = 0;
  // Why reading stopped before `frames`, or empty when the data just ended (truncated).
  virtual std::string error() = 0;

  int channels = 0;
  int rate = 0;
  std::int64_t frames = 0;  // per channel, as the file declares it
};

// Ogg Vorbis through libvorbisfile, from memory. InputError naming `origin` for a stream that is
// not Vorbis (Opus, FLAC-in-Ogg, ...), a broken header, or a chain of several streams.
std::unique_ptr<AudioSource> open_ogg_vorbis(std::string_view bytes, const std::string& origin);

}  // namespace sigcl::io
