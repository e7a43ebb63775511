#include "host/io/audio.h"

#include <sndfile.h>
#include <soxr.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "host/common/error.h"
#include "host/io/audio_container.h"
#include "host/io/input_file.h"

namespace sigcl::io {
namespace {

// libsndfile reads the bytes in memory through these callbacks.
struct Memory {
  const char* data;
  sf_count_t size;
  sf_count_t pos;
};

sf_count_t mem_length(void* u) { return static_cast<Memory*>(u)->size; }
sf_count_t mem_tell(void* u) { return static_cast<Memory*>(u)->pos; }
sf_count_t mem_seek(sf_count_t off, int whence, void* u) {
  auto* m = static_cast<Memory*>(u);
  const sf_count_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? m->pos : m->size;
  const sf_count_t to = base + off;
  if (to < 0 || to > m->size) return -1;
  return m->pos = to;
}
sf_count_t mem_read(void* dst, sf_count_t n, void* u) {
  auto* m = static_cast<Memory*>(u);
  const sf_count_t k = std::min(n, m->size - m->pos);
  if (k <= 0) return 0;
  std::memcpy(dst, m->data + m->pos, static_cast<std::size_t>(k));
  m->pos += k;
  return k;
}
sf_count_t mem_write(const void*, sf_count_t, void*) { return 0; }

// Sample encodings with simple decoders: PCM, float and the two G.711 laws (FLAC reports PCM).
bool plain_samples(int format) {
  switch (format & SF_FORMAT_SUBMASK) {
    case SF_FORMAT_PCM_S8: case SF_FORMAT_PCM_16: case SF_FORMAT_PCM_24: case SF_FORMAT_PCM_32:
    case SF_FORMAT_PCM_U8: case SF_FORMAT_FLOAT: case SF_FORMAT_DOUBLE: case SF_FORMAT_ULAW:
    case SF_FORMAT_ALAW:
      return true;
    default:
      return false;
  }
}

}  // namespace

std::vector<float> resample_audio(const std::vector<float>& in, int from_rate, int to_rate) {
  if (from_rate == to_rate || in.empty()) return in;
  const double ratio = static_cast<double>(to_rate) / from_rate;
  std::vector<float> out(static_cast<std::size_t>(std::floor(in.size() * ratio + 0.5)));
  if (out.empty()) return out;  // less than one output sample; libsoxr crashes on no output buffer
  std::size_t done = 0;
  const soxr_io_spec_t io = soxr_io_spec(SOXR_FLOAT32_I, SOXR_FLOAT32_I);
  const soxr_quality_spec_t q = soxr_quality_spec(SOXR_HQ, 0);
  const soxr_error_t err = soxr_oneshot(from_rate, to_rate, 1, in.data(), in.size(), nullptr, out.data(), out.size(),
                                        &done, &io, &q, nullptr);
  if (err) throw RuntimeError(std::string("resampling failed: ") + err);
  out.resize(done);
  return out;
}

Audio decode_audio(std::string_view bytes, const std::string& origin, int target_rate) {
  if (target_rate < 1) throw std::invalid_argument("decode_audio: target rate must be positive");
  if (bytes.empty()) fail_input(origin, "empty file, expected audio (WAV, AIFF or FLAC)");
  const AudioContainer file = audio_container(bytes, origin);
  const char* kind = file.kind;
  Memory mem{file.bytes.data(), static_cast<sf_count_t>(file.bytes.size()), 0};
  SF_VIRTUAL_IO vio{mem_length, mem_seek, mem_read, mem_write, mem_tell};
  SF_INFO info{};
  std::unique_ptr<SNDFILE, int (*)(SNDFILE*)> sf(sf_open_virtual(&vio, SFM_READ, &info, &mem), &sf_close);
  if (!sf) fail_input(origin, std::string("not a readable audio file (") + kind + "): " + sf_strerror(nullptr));
  if (!plain_samples(info.format))
    fail_input(origin, std::string("the ") + kind + " file holds compressed samples (format 0x" +
                           [&] {
                             char hex[16];
                             std::snprintf(hex, sizeof hex, "%04x", info.format & SF_FORMAT_SUBMASK);
                             return std::string(hex);
                           }() +
                           "); sigcl reads PCM, float, u-law or A-law samples: convert it, e.g. ffmpeg -i in.wav "
                           "-c:a pcm_s16le out.wav");
  if (info.channels < 1 || info.channels > kMaxAudioChannels)
    fail_input(origin, std::to_string(info.channels) + " channels, expected 1.." + std::to_string(kMaxAudioChannels));
  if (info.samplerate < 1 || info.samplerate > kMaxAudioRate)
    fail_input(origin, "sample rate " + std::to_string(info.samplerate) + " Hz is outside 1.." +
                           std::to_string(kMaxAudioRate));
  if (info.frames <= 0) fail_input(origin, "holds no audio samples");
  const double seconds = static_cast<double>(info.frames) / info.samplerate;
  if (seconds > kMaxAudioSeconds)
    fail_input(origin, number_text(seconds) + " s of audio, more than the limit of " +
                           std::to_string(static_cast<int>(kMaxAudioSeconds)) + " s");

  if (info.frames > kMaxDecodedAudioSamples)
    fail_input(origin, std::to_string(info.frames) + " samples per channel at " + std::to_string(info.samplerate) +
                           " Hz, more than the limit of " + std::to_string(kMaxDecodedAudioSamples) +
                           " (resample it to a lower rate first)");

  Audio a;
  a.source_rate = info.samplerate;
  a.source_channels = info.channels;
  a.source_frames = info.frames;
  std::vector<float> mono;
  mono.reserve(static_cast<std::size_t>(std::min<sf_count_t>(info.frames, 1 << 20)));  // grows with the data
  std::vector<float> chunk(static_cast<std::size_t>(4096) * info.channels);
  sf_count_t got = 0;
  while (got < info.frames) {
    const sf_count_t want = std::min<sf_count_t>(4096, info.frames - got);
    const sf_count_t k = sf_readf_float(sf.get(), chunk.data(), want);
    if (k <= 0) break;
    for (sf_count_t i = 0; i < k; ++i) {
      double sum = 0;
      for (int c = 0; c < info.channels; ++c) {
        const float v = chunk[static_cast<std::size_t>(i) * info.channels + c];
        if (!std::isfinite(v))
          fail_input(origin, "sample " + std::to_string(got + i) + " (channel " + std::to_string(c) + ") is " +
                                 number_text(v) + ", expected a finite value");
        sum += v;
      }
      mono.push_back(static_cast<float>(sum / info.channels));
    }
    got += k;
  }
  if (sf_error(sf.get()) != SF_ERR_NO_ERROR && got < info.frames)
    fail_input(origin, std::string("decoding failed: ") + sf_strerror(sf.get()));
  if (got < info.frames)
    fail_input(origin, "truncated: the header declares " + std::to_string(info.frames) + " frames, " +
                           std::to_string(got) + " could be read");
  a.sample_rate = target_rate;
  a.samples = resample_audio(mono, info.samplerate, target_rate);
  if (a.samples.empty())
    fail_input(origin, std::to_string(info.frames) + " samples at " + std::to_string(info.samplerate) +
                           " Hz are shorter than one sample at the model's " + std::to_string(target_rate) + " Hz");
  return a;
}

Audio load_audio(const std::string& path, int target_rate) {
  const std::string bytes = read_input_file(path);
  return decode_audio(bytes, path, target_rate);
}

}  // namespace sigcl::io
