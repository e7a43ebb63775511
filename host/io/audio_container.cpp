#include "host/io/audio_container.h"

#include <cstdint>
#include <vector>

#include "host/io/input_file.h"

namespace sigcl::io {
namespace {

constexpr const char* kReadable =
    "sigcl reads WAV, AIFF (PCM, float, u-law or A-law samples), FLAC and Ogg Vorbis; convert "
    "other formats "
    "first, e.g. ffmpeg -i in.mp3 out.flac";

std::uint32_t read32(std::string_view b, std::size_t at, bool big_endian) {
  const auto* u = reinterpret_cast<const unsigned char*>(b.data() + at);
  return big_endian ? std::uint32_t(u[0]) << 24 | std::uint32_t(u[1]) << 16 |
                          std::uint32_t(u[2]) << 8 | u[3]
                    : std::uint32_t(u[3]) << 24 | std::uint32_t(u[2]) << 16 |
                          std::uint32_t(u[1]) << 8 | u[0];
}

void put32(std::string& out, std::uint32_t v, bool big_endian) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>(v >> (big_endian ? 24 - 8 * i : 8 * i));
}

struct Chunk {
  std::string_view id, body;
};

// The chunks of a RIFF or IFF file after its 12-byte header, each checked to fit. A WAV data
// chunk of size 0xFFFFFFFF (written while streaming, length unknown) runs to the end.
std::vector<Chunk> chunks(std::string_view b, bool big_endian, const char* kind,
                          std::string_view sample_id, const std::string& origin) {
  std::vector<Chunk> out;
  for (std::size_t at = 12; at + 8 <= b.size();) {
    const std::string_view id = b.substr(at, 4);
    std::uint64_t len = read32(b, at + 4, big_endian);
    const std::size_t body = at + 8;
    if (id == sample_id && len == 0xFFFFFFFFu && !big_endian) len = b.size() - body;
    if (len > b.size() - body)
      fail_input(origin, std::string("truncated ") + kind + ": the " + quoted(id) +
                             " chunk declares " + std::to_string(len) + " bytes, the file holds " +
                             std::to_string(b.size() - body));
    out.push_back({id, b.substr(body, static_cast<std::size_t>(len))});
    at = body + static_cast<std::size_t>(len) + (len & 1);  // chunks are padded to even sizes
  }
  return out;
}

// `form` ("WAVE", "AIFF", "AIFC") with only the first chunk of each id in `keep`, in that order
// (the format before the samples, as libsndfile expects, wherever the file had them).
std::string rebuild(std::string_view b, bool big_endian, const char* kind, std::string_view form,
                    const std::vector<std::string_view>& keep, std::string_view format_id,
                    std::string_view sample_id, const std::string& origin) {
  const std::vector<Chunk> all = chunks(b, big_endian, kind, sample_id, origin);
  std::string body(form);
  for (const std::string_view id : keep) {
    const Chunk* first = nullptr;
    for (const Chunk& c : all)
      if (c.id == id) {
        first = &c;
        break;
      }
    if (!first) {
      if (id == format_id)
        fail_input(origin, std::string(kind) + " without a " + quoted(format_id) + " chunk");
      if (id == sample_id)
        fail_input(origin,
                   std::string(kind) + " without a " + quoted(sample_id) + " chunk of samples");
      continue;
    }
    body += id;
    put32(body, static_cast<std::uint32_t>(first->body.size()), big_endian);
    body += first->body;
    if (first->body.size() & 1) body += '\0';
  }
  std::string out(big_endian ? "FORM" : "RIFF");
  put32(out, static_cast<std::uint32_t>(body.size()), big_endian);
  return out + body;
}

}  // namespace

AudioContainer audio_container(std::string_view b, const std::string& origin) {
  auto at = [&](std::size_t pos, std::string_view magic) {
    return b.size() >= pos + magic.size() && b.substr(pos, magic.size()) == magic;
  };
  if (at(0, "RIFF") && at(8, "WAVE"))
    return {"WAV",
            rebuild(b, false, "WAV", "WAVE", {"fmt ", "fact", "data"}, "fmt ", "data", origin)};
  if (at(0, "FORM") && (at(8, "AIFF") || at(8, "AIFC")))
    return {"AIFF", rebuild(b, true, "AIFF", b.substr(8, 4), {"FVER", "COMM", "SSND"}, "COMM",
                            "SSND", origin)};
  if (at(0, "fLaC")) return {"FLAC", std::string(b)};
  if (at(0, "OggS")) return {"Ogg", std::string(b)};
  fail_input(origin, std::string("not a readable audio file: ") + kReadable);
}

}  // namespace sigcl::io
