#pragma once
// Speech audio: WAV, FLAC, OGG/Vorbis (whatever libsndfile reads), any rate and channel count,
// mixed to mono and resampled with libsoxr (high quality) to the model's rate.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace sigcl::io {

constexpr double kMaxAudioSeconds = 3600;      // one hour of speech per file
constexpr int kMaxAudioChannels = 64;
constexpr int kMaxAudioRate = 768000;

struct Audio {
  std::vector<float> samples;  // mono, at sample_rate
  int sample_rate = 0;
  int source_rate = 0;
  int source_channels = 0;
  std::int64_t source_frames = 0;
};

// `bytes` is the whole file. Empty, truncated or unreadable files, unknown formats, NaN/inf
// samples and audio longer than kMaxAudioSeconds are InputErrors naming `origin`.
Audio decode_audio(std::string_view bytes, const std::string& origin, int target_rate);
Audio load_audio(const std::string& path, int target_rate);

// Mono `samples` from `from_rate` to `to_rate` (libsoxr HQ); ⌊n·to/from + ½⌋ samples out.
std::vector<float> resample_audio(const std::vector<float>& samples, int from_rate, int to_rate);

}  // namespace sigcl::io
