#include <sndfile.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "host/io/audio.h"
#include "tests/support.h"
#include "tests/test_io_support.h"

using namespace sigcl;
using namespace sigcl::io;
using sigcl::test::check_input_error;

namespace {

// `seconds` of a `hz` sine in both channels of a stereo signal (left louder than right).
std::vector<float> stereo_sine(int rate, double seconds, double hz) {
  const int n = static_cast<int>(rate * seconds);
  std::vector<float> x(2 * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const float s = static_cast<float>(std::sin(2 * M_PI * hz * i / rate));
    x[2 * i] = 0.6f * s;
    x[2 * i + 1] = 0.2f * s;
  }
  return x;
}

// Correlation of x with a unit sine of `hz` at `rate`: ~amplitude/2 when x holds that tone.
double tone_power(const std::vector<float>& x, int rate, double hz) {
  double c = 0, s = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    c += x[i] * std::cos(2 * M_PI * hz * i / rate);
    s += x[i] * std::sin(2 * M_PI * hz * i / rate);
  }
  return 2 * std::sqrt(c * c + s * s) / static_cast<double>(x.size());
}

}  // namespace

TEST_CASE("audio: WAV, AIFF, FLAC and Ogg at any rate are mixed to mono and resampled",
          "[io][audio]") {
  const std::string dir = test::temp_dir();
  struct Case {
    const char* name;
    int format;
    int rate;
  };
  const Case cases[] = {{"a.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 44100},
                        {"b.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 16000},
                        {"c.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 48000},
                        {"d.aiff", SF_FORMAT_AIFF | SF_FORMAT_PCM_16, 22050},
                        {"f.wav", SF_FORMAT_WAV | SF_FORMAT_DOUBLE, 32000},
                        {"e.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_24, 24000},
                        {"g.ogg", SF_FORMAT_OGG | SF_FORMAT_VORBIS, 22050}};
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string path =
        test::write_sound(dir + "/" + c.name, c.format, c.rate, 2, stereo_sine(c.rate, 1.0, 440));
    const Audio a = load_audio(path, 24000);
    CHECK(a.sample_rate == 24000);
    CHECK(a.source_rate == c.rate);
    CHECK(a.source_channels == 2);
    CHECK(static_cast<double>(a.samples.size()) == Approx(24000).margin(2));
    // Mono is the channel mean (0.6 and 0.2 -> 0.4); the tone keeps its pitch through resampling.
    CHECK(tone_power(a.samples, 24000, 440) == Approx(0.4).margin(0.02));
    CHECK(tone_power(a.samples, 24000, 440 * 24000.0 / c.rate + 50) < 0.02);
  }
}

TEST_CASE("audio: resample_audio keeps length and tone", "[io][audio]") {
  std::vector<float> x(22050);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<float>(0.5 * std::sin(2 * M_PI * 300 * i / 22050.0));
  const auto y = resample_audio(x, 22050, 24000);
  CHECK(y.size() == 24000);
  CHECK(tone_power(y, 24000, 300) == Approx(0.5).margin(0.02));
  CHECK(resample_audio(x, 22050, 22050) == x);
}

TEST_CASE("audio: empty, truncated, unknown and missing files are refused naming the file",
          "[io][audio]") {
  const std::string dir = test::temp_dir();
  check_input_error([] { decode_audio("", "empty.wav", 24000); }, {"empty.wav", "empty"});
  check_input_error([] { decode_audio(std::string(1000, 'q'), "noise.bin", 24000); },
                    {"noise.bin", "not a readable audio file"});
  check_input_error([&] { load_audio(dir + "/missing.wav", 24000); },
                    {"missing.wav", "No such file"});
  // A WAV header with no samples.
  test::write_sound(dir + "/zero.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 16000, 1, {});
  check_input_error([&] { load_audio(dir + "/zero.wav", 24000); },
                    {"zero.wav", "no audio samples"});
  // Cut off in transfer: the data chunk declares more than the file holds.
  const std::string wav =
      test::read_bytes(test::write_sound(dir + "/full.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 16000,
                                         1, std::vector<float>(16000, 0.1f)));
  check_input_error([&] { decode_audio(wav.substr(0, wav.size() / 2), "cut.wav", 24000); },
                    {"cut.wav", "truncated"});
  check_input_error([&] { decode_audio(wav.substr(0, 30), "header.wav", 24000); }, {"header.wav"});
  const std::string flac =
      test::read_bytes(test::write_sound(dir + "/full.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_16,
                                         16000, 1, stereo_sine(16000, 2.0, 200)));
  check_input_error([&] { decode_audio(flac.substr(0, flac.size() / 2), "cut.flac", 24000); },
                    {"cut.flac"});
}

TEST_CASE("audio: ADPCM, MP3 and other formats are refused with what is read, a broken Ogg too",
          "[io][audio]") {
  const std::string dir = test::temp_dir();
  check_input_error(
      [] { decode_audio(std::string("ID3\x04") + std::string(200, '\0'), "a.mp3", 24000); },
      {"a.mp3", "not a readable audio file", "WAV", "FLAC", "Ogg", "convert"});
  const std::string ogg = test::read_bytes(test::write_sound(
      dir + "/a.ogg", SF_FORMAT_OGG | SF_FORMAT_VORBIS, 22050, 1, std::vector<float>(22050, 0.1f)));
  check_input_error([&] { decode_audio(ogg.substr(0, 200), "cut.ogg", 24000); },
                    {"cut.ogg", "Vorbis"});
  // Two streams chained (libsndfile draws each file's serial number at random): refused after
  // the file was opened, and the decoder's state is freed (the sanitizer suite checks).
  std::string second;
  for (int attempt = 0;
       attempt < 5 && (second.empty() || second.substr(14, 4) == ogg.substr(14, 4)); ++attempt)
    second = test::read_bytes(test::write_sound(dir + "/b.ogg", SF_FORMAT_OGG | SF_FORMAT_VORBIS,
                                                16000, 2, std::vector<float>(3200, 0.2f)));
  REQUIRE(second.substr(14, 4) != ogg.substr(14, 4));
  check_input_error([&] { decode_audio(ogg + second, "chain.ogg", 24000); },
                    {"chain.ogg", "a chain of 2 Ogg streams"});
  const auto opus = test::write_sound(dir + "/a.opus", SF_FORMAT_OGG | SF_FORMAT_OPUS, 48000, 1,
                                      std::vector<float>(4800, 0.1f));
  check_input_error([&] { load_audio(opus, 24000); }, {"a.opus", "not a Vorbis stream", "convert"});
  const auto adpcm = test::write_sound(dir + "/b.wav", SF_FORMAT_WAV | SF_FORMAT_IMA_ADPCM, 22050,
                                       1, std::vector<float>(2205, 0.1f));
  check_input_error([&] { load_audio(adpcm, 24000); }, {"b.wav", "compressed samples", "PCM"});
  for (const auto& [name, format] :
       {std::pair<const char*, int>{"c.au", SF_FORMAT_AU | SF_FORMAT_PCM_16},
        {"d.w64", SF_FORMAT_W64 | SF_FORMAT_PCM_16},
        {"e.rf64", SF_FORMAT_RF64 | SF_FORMAT_PCM_16},
        {"f.caf", SF_FORMAT_CAF | SF_FORMAT_PCM_16}}) {
    const auto path =
        test::write_sound(dir + "/" + name, format, 8000, 1, std::vector<float>(800, 0.1f));
    check_input_error([&] { load_audio(path, 24000); }, {name, "not a readable audio file"});
  }
}

TEST_CASE("audio: NaN or infinite samples are refused with their position", "[io][audio]") {
  const std::string dir = test::temp_dir();
  for (float bad :
       {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    std::vector<float> x(2000, 0.1f);
    x[2 * 700 + 1] = bad;  // frame 700, right channel
    test::write_sound(dir + "/bad.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 8000, 2, x);
    check_input_error([&] { load_audio(dir + "/bad.wav", 24000); },
                      {"bad.wav", "sample 700", "channel 1", "finite"});
  }
}

TEST_CASE("audio: float samples far beyond full scale are refused (the resampler overflowed them)",
          "[io][audio]") {
  // Found by the fuzzer (fuzz/regressions/audio/float_sample_near_max_overflows_resampler): a
  // float WAV holding 1.7e38 resampled to infinity.
  const std::string dir = test::temp_dir();
  std::vector<float> x(400, 0.1f);
  x[123] = 1.7e38f;
  test::write_sound(dir + "/loud.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 128, 1, x);
  check_input_error([&] { load_audio(dir + "/loud.wav", 24000); },
                    {"loud.wav", "sample 123", "limit", "full scale"});
  x[123] = 2.5f;  // a little over full scale is audio that clipped, and is read
  test::write_sound(dir + "/hot.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 128, 1, x);
  CHECK(load_audio(dir + "/hot.wav", 24000).samples.size() == 75000);
}

TEST_CASE("audio: longer than the limit is refused before decoding", "[io][audio]") {
  const std::string dir = test::temp_dir();
  // At 1 Hz, a few thousand samples are more than an hour.
  const int frames = static_cast<int>(kMaxAudioSeconds) + 5;
  test::write_sound(dir + "/long.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 1, 1,
                    std::vector<float>(frames, 0.0f));
  check_input_error([&] { load_audio(dir + "/long.wav", 24000); },
                    {"long.wav", "more than the limit"});
}
