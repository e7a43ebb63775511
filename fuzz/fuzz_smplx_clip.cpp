// SMPL-X gesture clips (.npz with poses/trans/mocap_frame_rate), resampled to 30 FPS, rot6d.
#include <cmath>

#include "fuzz/harness.h"
#include "host/io/smplx_clip.h"
#include "host/motion/skeleton.h"

SIGCL_FUZZ_TARGET(smplx_clip) {
  using namespace sigcl;
  const io::MotionClip clip = io::parse_smplx_clip(std::string(bytes), "fuzz.npz");
  fuzz::expect(clip.n_frames >= 1, "smplx_clip", "a clip with no frames");
  fuzz::expect(clip.n_frames <= io::kMaxClipSeconds * motion::kFps + 1, "smplx_clip",
               "a clip longer than the limit");
  fuzz::expect(clip.rot6d.size() == std::size_t(clip.n_frames) * motion::kRotChannels, "smplx_clip",
               "rot6d size");
  fuzz::expect(clip.trans.size() == std::size_t(clip.n_frames) * 3, "smplx_clip", "trans size");
  for (float v : clip.rot6d)
    fuzz::expect(std::isfinite(v) && std::fabs(v) <= 1.0001f, "smplx_clip", "rot6d not a rotation");
  for (float v : clip.trans) fuzz::expect(std::isfinite(v), "smplx_clip", "non-finite translation");
}
