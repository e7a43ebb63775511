#pragma once
// One decoder's view of an audio file for decode_audio (audio.cpp), which checks what it reports
// against the limits of audio.h before reading any sample.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace sigcl::io {

// A file's bytes in memory, read through a decoder's I/O callbacks (libsndfile's, libvorbisfile's).
struct MemoryStream {
  const char* data = nullptr;
  std::int64_t size = 0;
  std::int64_t pos = 0;

  // Copies up to n bytes to dst; the number copied.
  std::int64_t read(void* dst, std::int64_t n);
  // Moves to `offset` from SEEK_SET, SEEK_CUR or SEEK_END; false (pos unchanged) outside [0, size].
  bool seek(std::int64_t offset, int whence);
};

class AudioSource {
 public:
  virtual ~AudioSource() = default;
  // Up to `n` frames of interleaved samples into `interleaved` (room for n * channels); the
  // number read, 0 at the end or on an error.
  virtual std::int64_t read(float* interleaved, std::int64_t n) = 0;
  // Why reading stopped before `frames`, or empty when the data just ended (truncated).
  virtual std::string error() = 0;

  // As the file declares them; decode_audio checks them against the limits.
  std::int64_t channels = 0;
  std::int64_t rate = 0;
  std::int64_t frames = 0;  // per channel
};

// Ogg Vorbis through libvorbisfile, from memory. InputError naming `origin` for a stream that is
// not Vorbis (Opus, FLAC-in-Ogg, ...), a broken header, or a chain of several streams.
std::unique_ptr<AudioSource> open_ogg_vorbis(std::string_view bytes, const std::string& origin);

}  // namespace sigcl::io
