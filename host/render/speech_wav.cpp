#include <sndfile.h>

#include <cstring>

#include "host/common/error.h"
#include "host/io/audio.h"
#include "host/render/outputs.h"

namespace sigcl::render {
namespace {

// libsndfile writes into a growing string through its virtual I/O.
struct Memory {
  std::string bytes;
  sf_count_t pos = 0;
};
sf_count_t mem_length(void* u) {
  return static_cast<sf_count_t>(static_cast<Memory*>(u)->bytes.size());
}
sf_count_t mem_seek(sf_count_t offset, int whence, void* u) {
  auto* m = static_cast<Memory*>(u);
  const sf_count_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? m->pos : mem_length(u);
  if (base + offset < 0) return -1;
  m->pos = base + offset;
  return m->pos;
}
sf_count_t mem_read(void* ptr, sf_count_t n, void* u) {
  auto* m = static_cast<Memory*>(u);
  const sf_count_t left = std::max<sf_count_t>(0, mem_length(u) - m->pos);
  n = std::min(n, left);
  std::memcpy(ptr, m->bytes.data() + m->pos, static_cast<std::size_t>(n));
  m->pos += n;
  return n;
}
sf_count_t mem_write(const void* ptr, sf_count_t n, void* u) {
  auto* m = static_cast<Memory*>(u);
  const auto end = static_cast<std::size_t>(m->pos + n);
  if (m->bytes.size() < end) m->bytes.resize(end);
  std::memcpy(&m->bytes[static_cast<std::size_t>(m->pos)], ptr, static_cast<std::size_t>(n));
  m->pos += n;
  return n;
}
sf_count_t mem_tell(void* u) { return static_cast<Memory*>(u)->pos; }

}  // namespace

std::string speech_wav(const std::string& audio_path, int rate) {
  const io::Audio audio = io::load_audio(audio_path, rate);
  SF_VIRTUAL_IO io{mem_length, mem_seek, mem_read, mem_write, mem_tell};
  Memory mem;
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open_virtual(&io, SFM_WRITE, &info, &mem);
  if (!f) throw RuntimeError(std::string("libsndfile: cannot write WAV: ") + sf_strerror(nullptr));
  // Resampling may overshoot full scale a little; clipping is what a player would do.
  sf_command(f, SFC_SET_CLIPPING, nullptr, SF_TRUE);
  const auto n = static_cast<sf_count_t>(audio.samples.size());
  const sf_count_t written = sf_write_float(f, audio.samples.data(), n);
  sf_close(f);
  if (written != n) throw RuntimeError("libsndfile: the WAV of " + audio_path + " was cut short");
  return mem.bytes;
}

}  // namespace sigcl::render
