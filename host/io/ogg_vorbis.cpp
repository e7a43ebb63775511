// Ogg Vorbis is decoded with libvorbisfile rather than libsndfile: libsndfile's Ogg reader leaks
// libvorbis's codec setup (5.7 KB, from vorbis_info_init) on every file whose headers do not
// parse, which the fuzzer found; libvorbisfile clears its state on every failed open.
#include <vorbis/vorbisfile.h>

#include <algorithm>

#include "host/io/audio_source.h"
#include "host/io/input_file.h"

namespace sigcl::io {
namespace {

std::size_t mem_read(void* dst, std::size_t size, std::size_t count, void* u) {
  if (size == 0) return 0;
  auto* m = static_cast<MemoryStream*>(u);
  const auto items =
      static_cast<std::size_t>(std::min<std::int64_t>(count, (m->size - m->pos) / size));
  return static_cast<std::size_t>(m->read(dst, static_cast<std::int64_t>(items * size))) / size;
}
int mem_seek(void* u, ogg_int64_t off, int whence) {
  return static_cast<MemoryStream*>(u)->seek(off, whence) ? 0 : -1;
}
long mem_tell(void* u) { return static_cast<long>(static_cast<MemoryStream*>(u)->pos); }

const char* vorbis_error(long code) {
  switch (code) {
    case OV_EREAD: return "read error";
    case OV_ENOTVORBIS:
      return "not a Vorbis stream (sigcl reads Ogg Vorbis; Ogg Opus or FLAC-in-Ogg: convert it)";
    case OV_EVERSION: return "unsupported Vorbis version";
    case OV_EBADHEADER: return "broken Vorbis header";
    case OV_EBADLINK: return "broken link in the stream";
    case OV_EFAULT: return "internal decoder fault";
    case OV_EINVAL: return "invalid stream";
    default: return "unreadable stream";
  }
}

// Owns an opened OggVorbis_File as a member, so that it is cleared also when the source's
// constructor throws after opening it.
struct VorbisFile {
  OggVorbis_File vf{};
  bool open = false;
  VorbisFile() = default;
  VorbisFile(const VorbisFile&) = delete;
  VorbisFile& operator=(const VorbisFile&) = delete;
  ~VorbisFile() {
    if (open) ov_clear(&vf);
  }
};

class OggVorbisSource final : public AudioSource {
 public:
  OggVorbisSource(std::string_view bytes, const std::string& origin)
      : mem_{bytes.data(), static_cast<std::int64_t>(bytes.size()), 0} {
    const ov_callbacks io{mem_read, mem_seek, nullptr, mem_tell};
    const int opened =
        ov_open_callbacks(&mem_, &file_.vf, nullptr, 0, io);  // clears it itself on failure
    if (opened < 0)
      fail_input(origin, std::string("not a readable audio file (Ogg): ") + vorbis_error(opened));
    file_.open = true;
    if (ov_streams(&file_.vf) != 1)
      fail_input(origin, "a chain of " + std::to_string(ov_streams(&file_.vf)) +
                             " Ogg streams, expected one");
    const vorbis_info* vi = ov_info(&file_.vf, -1);
    if (!vi) fail_input(origin, "not a readable audio file (Ogg): no stream information");
    channels = vi->channels;
    rate = vi->rate;
    const ogg_int64_t total = ov_pcm_total(&file_.vf, -1);
    frames = total < 0 ? 0 : total;
  }
  std::int64_t read(float* interleaved, std::int64_t n) override {
    std::int64_t done = 0;
    while (done < n) {
      float** planes = nullptr;
      int link = 0;
      const long k = ov_read_float(&file_.vf, &planes,
                                   static_cast<int>(std::min<std::int64_t>(n - done, 4096)), &link);
      if (k == OV_HOLE) continue;  // a gap in the data: the decoder resynchronises on the next page
      if (k < 0) {
        error_ = vorbis_error(k);
        break;
      }
      if (k == 0) break;
      for (long i = 0; i < k; ++i)
        for (int c = 0; c < channels; ++c) interleaved[(done + i) * channels + c] = planes[c][i];
      done += k;
    }
    return done;
  }
  std::string error() override { return error_; }

 private:
  MemoryStream mem_;
  VorbisFile file_;
  std::string error_;
};

}  // namespace

std::unique_ptr<AudioSource> open_ogg_vorbis(std::string_view bytes, const std::string& origin) {
  return std::make_unique<OggVorbisSource>(bytes, origin);
}

}  // namespace sigcl::io
