#pragma once
// The files `sigcl render` makes from a scene.
#include <string>

#include "host/render/scene.h"

namespace sigcl::render {

// Video frame size: front and side views of 640x720 each (even sizes for yuv420p).
constexpr int kVideoWidth = 1280;
constexpr int kVideoHeight = 720;
// Contact sheet: kSheetColumns x kSheetRows frames spread evenly over the motion.
constexpr int kSheetColumns = 4;
constexpr int kSheetRows = 3;
constexpr int kSheetCellWidth = 480;  // one frame, both views
constexpr int kSheetCellHeight = 270;

// The speech as 16-bit PCM WAV bytes, mono at `rate` (read and checked as generate reads it).
std::string speech_wav(const std::string& audio_path, int rate);
constexpr int kSpeechRate = 24000;

// Each returns the file's bytes; `sigcl render` writes them all together or none.

// PNG contact sheet.
std::string sheet_png(const Scene& scene);

// H.264 MP4 at the scene's fps, with `wav` (bytes; empty for none) as an AAC track. Frames are
// drawn with cairo and piped as raw BGRA into the `ffmpeg` program (found on PATH, or
// $SIGCL_FFMPEG), which encodes; RuntimeError when it is missing or fails.
std::string mp4_bytes(const Scene& scene, const std::string& wav);

// A self-contained HTML page that plays the motion in 3D with the speech: three.js (read from
// `three_js`, Debian's libjs-three) and the motion and audio inlined. `?t=SECONDS` in the page's
// address shows that moment, paused (for screenshots).
std::string viewer_html(const Scene& scene, const std::string& wav, const std::string& three_js);
constexpr const char* kThreeJsPath = "/usr/share/javascript/three/build/three.min.js";

}  // namespace sigcl::render
