#pragma once
// The HTML/JS of the three.js viewer (viewer_page.cpp), with placeholders that html.cpp fills.
namespace sigcl::render {

// Placeholders: @THREE_JS@ (the library's source), @DATA@ (a JSON object: fps, frames, parents,
// names, highlights, title), @MOTION@ (base64 float32 [frames, 55, 3]), @AUDIO@ (base64 WAV or
// empty).
extern const char* const kViewerPage;

}  // namespace sigcl::render
