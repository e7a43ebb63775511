// Speech audio: the container allowlist, libsndfile decoding, mono mix, libsoxr resampling.
#include <cmath>

#include "fuzz/harness.h"
#include "host/io/audio.h"

SIGCL_FUZZ_TARGET(audio) {
  using namespace sigcl;
  constexpr int kRate = 2400;  // the tiny model's rate: resampling runs on every input
  const io::Audio a = io::decode_audio(bytes, "fuzz.wav", kRate);
  fuzz::expect(a.sample_rate == kRate, "audio", "another rate than asked for");
  fuzz::expect(a.source_frames >= 1 && a.source_rate >= 1 && a.source_channels >= 1, "audio",
               "source facts");
  fuzz::expect(static_cast<double>(a.source_frames) / a.source_rate <= io::kMaxAudioSeconds,
               "audio", "audio longer than kMaxAudioSeconds");
  const double expected =
      std::floor(static_cast<double>(a.source_frames) * kRate / a.source_rate + 0.5);
  fuzz::expect(std::fabs(static_cast<double>(a.samples.size()) - expected) <= 1, "audio",
               "resampled length");
  for (float v : a.samples) fuzz::expect(std::isfinite(v), "audio", "a non-finite sample");
}
